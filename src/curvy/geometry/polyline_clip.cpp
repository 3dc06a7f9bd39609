// Open polylines clipped by polygons (intersection_polylines / difference_polylines).
//
// Clipper 1 clips open paths in its scan-beam sweep over every vertex of every
// line and ring: a layer of curvy support lines (points 0.2 mm apart, ~10^4 of
// them) against a ring of ~10^3 edges spent most of its time walking the
// active-edge list, in the one serial stage of the pattern. Most segments of
// such lines cross no ring at all, so here each segment asks a uniform grid of
// the rings' edges for the edges near it; only segments that touch an edge are
// split, and the inside/outside state is carried along the line.
//
// Exactness: coordinates are integers (micrometres) well below 2^26, so the
// orientation tests below are exact in double. The break parameters come from
// exact orientations; the state of a piece between two breaks flips at a proper
// crossing and is asked of the rings (point in polygon, crossing count) after
// anything degenerate (a line through a ring's vertex, along an edge, or starting
// on one). Pieces keep the order and direction of their line (Clipper may
// reverse open paths and reorders them).
//
// The rings are those of well-formed ExPolygons (Clipper's output: simple,
// holes inside their contour, islands disjoint), so even-odd crossing counts
// equal the non-zero rule.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "curvy/geometry/polygon.hpp"
#include "curvy/geometry/segment_grid.hpp"

namespace curvy::geo {

namespace {

struct Edge {
  Point a, b;
};

double orient(const Point& p, const Point& q, const Point& r) {
  return double(q.X - p.X) * double(r.Y - p.Y) - double(q.Y - p.Y) * double(r.X - p.X);
}

// Uniform grid over the edges of the clip rings (integer coordinates, the rings'
// own); an edge is listed in every cell a piece of it (no longer than a cell) touches.
// Immutable once built: a query marks what it visited in its thread's scratch
// (GridQuery, as SegmentGrid's), so threads may share one.
class EdgeGrid {
 public:
  explicit EdgeGrid(const ExPolygons& clip) {
    for (const auto& e : clip) {
      add_ring(e.contour);
      for (const auto& h : e.holes) add_ring(h);
    }
    if (edges_.empty()) return;
    for (const auto& ed : edges_) { box_.add(ed.a); box_.add(ed.b); }
    const double w = double(box_.max_x - box_.min_x) + 1, h = double(box_.max_y - box_.min_y) + 1;
    // About two edges per cell on average, never finer than 20 um.
    cell_ = std::max(20.0, std::sqrt(w * h / double(edges_.size())) * 1.4);
    nx_ = std::max(1, int(std::min(4096.0, std::ceil(w / cell_))));
    ny_ = std::max(1, int(std::min(4096.0, std::ceil(h / cell_))));
    cell_ = std::max(w / nx_, h / ny_);
    std::vector<std::pair<uint32_t, uint32_t>> entries;  // (cell, edge)
    for (uint32_t k = 0; k < edges_.size(); ++k)
      cover(edges_[k].a, edges_[k].b, [&](int x, int y) { entries.push_back({uint32_t(y * nx_ + x), k}); });
    std::sort(entries.begin(), entries.end());
    entries.erase(std::unique(entries.begin(), entries.end()), entries.end());
    start_.assign(size_t(nx_) * size_t(ny_) + 1, 0);
    for (const auto& [c, k] : entries) start_[c + 1]++;
    for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    ids_.resize(entries.size());
    for (size_t k = 0; k < entries.size(); ++k) ids_[k] = entries[k].second;
  }

  bool empty() const { return edges_.empty(); }
  const BBox2& box() const { return box_; }
  const Edge& edge(uint32_t k) const { return edges_[k]; }

  // Calls f(edge index) once for each edge listed in a cell the segment p-q touches.
  template <class F>
  void visit(const Point& p, const Point& q, F&& f) const {
    GridQuery query(edges_.size());
    cover(p, q, [&](int x, int y) {
      const size_t c = size_t(y) * size_t(nx_) + size_t(x);
      for (uint32_t i = start_[c]; i < start_[c + 1]; ++i) {
        const uint32_t k = ids_[i];
        if (!query.first(k)) continue;
        f(k);
      }
    });
  }

  // Whether (mx, my) is inside the rings: crossings of the ray to +x, even-odd.
  bool inside(double mx, double my) const {
    if (edges_.empty() || my < double(box_.min_y) || my > double(box_.max_y) || mx < double(box_.min_x) ||
        mx > double(box_.max_x))
      return false;
    GridQuery query(edges_.size());
    const int y = std::clamp(int((my - double(box_.min_y)) / cell_), 0, ny_ - 1);
    const int x0 = std::clamp(int((mx - double(box_.min_x)) / cell_), 0, nx_ - 1);
    bool in = false;
    for (int x = x0; x < nx_; ++x) {
      const size_t c = size_t(y) * size_t(nx_) + size_t(x);
      for (uint32_t i = start_[c]; i < start_[c + 1]; ++i) {
        const uint32_t k = ids_[i];
        if (!query.first(k)) continue;
        const Edge& e = edges_[k];
        const double ay = double(e.a.Y), by = double(e.b.Y);
        if ((ay > my) == (by > my)) continue;
        const double xi = double(e.a.X) + (my - ay) * double(e.b.X - e.a.X) / (by - ay);
        if (xi > mx) in = !in;
      }
    }
    return in;
  }

 private:
  void add_ring(const Path& r) {
    if (r.size() < 3) return;
    for (size_t k = 0; k < r.size(); ++k) {
      const Point& a = r[k];
      const Point& b = r[(k + 1) % r.size()];
      if (a != b) edges_.push_back({a, b});
    }
  }
  int cx(double x) const { return std::clamp(int((x - double(box_.min_x)) / cell_), 0, nx_ - 1); }
  int cy(double y) const { return std::clamp(int((y - double(box_.min_y)) / cell_), 0, ny_ - 1); }
  // The cells touched by pieces (no longer than a cell) of a-b, each grown by one unit.
  template <class F>
  void cover(const Point& a, const Point& b, F&& f) const {
    const double ax = double(a.X), ay = double(a.Y), dx = double(b.X - a.X), dy = double(b.Y - a.Y);
    // Any count of pieces covers the segment (each piece adds its own box): sqrt, not the
    // slower std::hypot, is exact enough.
    const int pieces = std::max(1, int(std::ceil(std::sqrt(dx * dx + dy * dy) / cell_)));
    for (int k = 0; k < pieces; ++k) {
      const double t0 = double(k) / pieces, t1 = double(k + 1) / pieces;
      const double x0 = ax + dx * t0, x1 = ax + dx * t1, y0 = ay + dy * t0, y1 = ay + dy * t1;
      const int gx0 = cx(std::min(x0, x1) - 1), gx1 = cx(std::max(x0, x1) + 1);
      const int gy0 = cy(std::min(y0, y1) - 1), gy1 = cy(std::max(y0, y1) + 1);
      for (int y = gy0; y <= gy1; ++y)
        for (int x = gx0; x <= gx1; ++x) f(x, y);
    }
  }

  std::vector<Edge> edges_;
  BBox2 box_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<uint32_t> start_, ids_;
};

struct Break {
  double t;
  bool proper;  // a proper crossing (the state flips here), else degenerate
};

// Keeps the pieces of each line inside (keep_inside) or outside the rings.
Paths clip(const Paths& lines, const ExPolygons& clip_rings, bool keep_inside) {
  Paths out;
  const EdgeGrid grid(clip_rings);
  if (grid.empty()) {
    if (!keep_inside)
      for (const auto& l : lines)
        if (l.size() >= 2) out.push_back(l);
    return out;
  }
  const BBox2& box = grid.box();
  std::vector<Break> breaks;
  for (const Path& line : lines) {
    if (line.size() < 2) continue;
    Path cur;  // the piece being kept
    auto flush = [&] {
      if (cur.size() >= 2) out.push_back(std::move(cur));
      cur.clear();
    };
    auto keep = [&](const Point& p) {
      if (cur.empty() || cur.back() != p) cur.push_back(p);
    };
    bool known = false, in = false;  // the state at the start of the next piece
    for (size_t s = 0; s + 1 < line.size(); ++s) {
      const Point& p = line[s];
      const Point& q = line[s + 1];
      if (p == q) continue;
      breaks.clear();
      const bool off_box = std::max(p.X, q.X) < box.min_x || std::min(p.X, q.X) > box.max_x ||
                           std::max(p.Y, q.Y) < box.min_y || std::min(p.Y, q.Y) > box.max_y;
      if (!off_box) {
        grid.visit(p, q, [&](uint32_t k) {
          const Edge& e = grid.edge(k);
          const double o1 = orient(p, q, e.a), o2 = orient(p, q, e.b);
          if ((o1 > 0 && o2 > 0) || (o1 < 0 && o2 < 0)) return;
          const double o3 = orient(e.a, e.b, p), o4 = orient(e.a, e.b, q);
          if ((o3 > 0 && o4 > 0) || (o3 < 0 && o4 < 0)) return;
          if (o1 == 0 && o2 == 0) {
            // Collinear: the overlap's ends (if any) are breaks.
            const double dx = double(q.X - p.X), dy = double(q.Y - p.Y), l2 = dx * dx + dy * dy;
            for (const Point& v : {e.a, e.b}) {
              const double t = (double(v.X - p.X) * dx + double(v.Y - p.Y) * dy) / l2;
              if (t > 0 && t < 1) breaks.push_back({t, false});
            }
            breaks.push_back({0.0, false});  // the state along the edge is asked again
            return;
          }
          const double t = o3 / (o3 - o4);
          const bool proper = o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0;
          breaks.push_back({std::clamp(t, 0.0, 1.0), proper});
        });
      }
      if (off_box) known = true, in = false;  // wholly outside the rings' box
      std::sort(breaks.begin(), breaks.end(), [](const Break& a, const Break& b) { return a.t < b.t; });
      double t_prev = 0;
      size_t b = 0;
      const double dx = double(q.X - p.X), dy = double(q.Y - p.Y);
      auto at = [&](double t) {
        if (t <= 0) return p;
        if (t >= 1) return q;
        return Point{p.X + Coord(std::llround(dx * t)), p.Y + Coord(std::llround(dy * t))};
      };
      // Pieces [t_prev, t_next] between breaks; coincident breaks form one.
      while (true) {
        double t_next = 1;
        bool flip = false, degenerate = false;
        size_t e = b;
        if (b < breaks.size()) {
          t_next = breaks[b].t;
          int n_at = 0;
          while (e < breaks.size() && breaks[e].t == t_next) {
            degenerate |= !breaks[e].proper;
            ++n_at;
            ++e;
          }
          flip = !degenerate && n_at % 2 == 1;
          degenerate |= n_at > 1;
          if (t_next <= 0 || t_next >= 1) degenerate = true;  // on a vertex of the line
        }
        if (t_next > t_prev) {
          if (!known) {
            const double tm = 0.5 * (t_prev + t_next);
            in = grid.inside(double(p.X) + dx * tm, double(p.Y) + dy * tm);
            known = true;
          }
          if (in == keep_inside) {
            keep(at(t_prev));
            keep(at(t_next));
          } else {
            flush();
          }
        }
        if (b >= breaks.size()) break;
        // Past the break(s) at t_next.
        if (degenerate) known = false;
        else if (flip) in = !in;
        t_prev = t_next;
        b = e;
      }
    }
    flush();
  }
  return out;
}

}  // namespace

Paths intersection_polylines(const Paths& lines, const ExPolygons& clip_rings) {
  if (clip_rings.empty()) return {};
  return clip(lines, clip_rings, true);
}

Paths difference_polylines(const Paths& lines, const ExPolygons& clip_rings) {
  if (clip_rings.empty()) return lines;
  return clip(lines, clip_rings, false);
}

}  // namespace curvy::geo

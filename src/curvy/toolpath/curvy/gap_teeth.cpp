#include "curvy/toolpath/curvy/gap_teeth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "curvy/geometry/segment_grid.hpp"
#include "curvy/toolpath/detail/grazing_cut.hpp"
#include "curvy/toolpath/detail/layer_parts.hpp"

namespace curvy::curvy_phase {
namespace {

using Lines = std::vector<std::vector<Vec2d>>;

// How many nearest path points a gap tries before it is given up.
constexpr int kCandidates = 12;

// dist[c] = min(dist[c], distance from cell c's centre to a–b), for cells within r of it
// (the box around it; `dist` holds squared distances).
void stamp_segment(const geo::RasterGrid& g, std::vector<float>& dist, Vec2d a, Vec2d b, double r) {
  const int x0 = std::max(0, int(std::floor((std::min(a.x, b.x) - r - g.x0) / g.cell)));
  const int x1 = std::min(g.nx - 1, int(std::floor((std::max(a.x, b.x) + r - g.x0) / g.cell)));
  const int y0 = std::max(0, int(std::floor((std::min(a.y, b.y) - r - g.y0) / g.cell)));
  const int y1 = std::min(g.ny - 1, int(std::floor((std::max(a.y, b.y) + r - g.y0) / g.cell)));
  const Vec2d d = b - a;
  const double len2 = dot(d, d), inv = len2 > 1e-18 ? 1 / len2 : 0;
  for (int y = y0; y <= y1; ++y) {
    const double qy = g.y0 + (y + 0.5) * g.cell - a.y;
    float* const row = dist.data() + size_t(y) * size_t(g.nx);
    for (int x = x0; x <= x1; ++x) {
      const double qx = g.x0 + (x + 0.5) * g.cell - a.x;
      const double t = std::clamp((qx * d.x + qy * d.y) * inv, 0.0, 1.0);
      const double ex = qx - t * d.x, ey = qy - t * d.y;
      row[x] = std::min(row[x], float(ex * ex + ey * ey));
    }
  }
}

// Only what lies near the cells to cover (the window) is stamped.
void stamp_polyline(const geo::RasterGrid& g, std::vector<float>& dist, const std::vector<Vec2d>& l, double r,
                    const detail::Window& box) {
  if (l.size() == 1 && box.meets(l[0], l[0])) stamp_segment(g, dist, l[0], l[0], r);
  for (size_t k = 0; k + 1 < l.size(); ++k)
    if (box.meets(l[k], l[k + 1])) stamp_segment(g, dist, l[k], l[k + 1], r);
}

// Whether a–b runs inside the domain (sampled every half cell, the first cell's length
// from a left out: a path point may sit on the domain's rim).
bool in_domain(const GapTeethInput& in, Vec2d a, Vec2d b) {
  const geo::RasterGrid& g = *in.grid;
  const double len = norm(b - a);
  const int n = std::max(1, int(std::ceil(len / (0.5 * g.cell))));
  for (int m = 0; m <= n; ++m) {
    const double t = double(m) / n;
    if (t * len < g.cell) continue;
    int cx = 0, cy = 0;
    if (!g.locate(a + (b - a) * t, cx, cy) || !(*in.dom)[g.index(cx, cy)]) return false;
  }
  return true;
}

// The path point `base_mm` along path from index k (forward, or else backward); -1 if
// the path is too short both ways.
long base_index(const std::vector<Vec2d>& path, size_t k, double base_mm) {
  double s = 0;
  for (size_t j = k + 1; j < path.size(); ++j) {
    s += norm(path[j] - path[j - 1]);
    if (s >= base_mm) return long(j);
  }
  s = 0;
  for (size_t j = k; j-- > 0;) {
    s += norm(path[j + 1] - path[j]);
    if (s >= base_mm) return long(j);
  }
  return -1;
}

bool grazes(const GapTeethInput& in, Vec2d a, Vec2d b) {
  return in.perimeters && detail::grazes_perimeter(*in.perimeters, a, b, in.contact_mm);
}

struct Candidate {
  bool along;  // within kToothAlongFieldDeg of B^i at the tip
  double key;  // distance (along), or the angle off B^i (the rest)
  size_t path, k;
};

// The tooth from path point k out to `tip` and back to the point `base` mm along; false
// when it leaves the domain (or grazes a perimeter, unless allowed).
bool try_tooth(const GapTeethInput& in, std::vector<Vec2d>& path, size_t k, Vec2d tip, double base, bool allow_grazing,
               std::vector<float>& dist, double r, Lines* teeth_out) {
  const long k2 = base_index(path, k, base);
  if (k2 < 0) return false;
  const Vec2d p = path[k], p2 = path[size_t(k2)];
  if (!in_domain(in, p, tip) || !in_domain(in, p2, tip)) return false;
  if (!allow_grazing && (grazes(in, p, tip) || grazes(in, tip, p2))) return false;
  const size_t first = std::min(k, size_t(k2)), second = std::max(k, size_t(k2));
  std::vector<Vec2d> out(path.begin(), path.begin() + long(first) + 1);
  out.push_back(tip);
  out.insert(out.end(), path.begin() + long(second), path.end());
  path = std::move(out);
  stamp_segment(*in.grid, dist, p, tip, r);
  stamp_segment(*in.grid, dist, tip, p2, r);
  if (teeth_out) teeth_out->push_back({p, tip, p2});
  return true;
}

// A tooth from one of the path points nearest to `tip`; false when none fits.
bool grow_tooth(const GapTeethInput& in, Lines& paths, Vec2d tip, std::vector<float>& dist, double r, Lines* teeth_out) {
  const double reach = 1.5 * in.d_max, base = 1.2 * in.w;
  double b_angle = 0;
  bool has_field = false;
  if (in.field) {
    int cx = 0, cy = 0;
    if (in.grid->locate(tip, cx, cy)) {
      b_angle = in.field->cell_angle(in.grid->index(cx, cy));
      has_field = true;
    }
  }
  std::vector<Candidate> near;
  for (size_t pi = 0; pi < paths.size(); ++pi)
    for (size_t k = 0; k < paths[pi].size(); ++k) {
      const Vec2d v = tip - paths[pi][k];
      const double d = norm(v);
      if (d > reach || d < 1e-9) continue;
      double off = 0;  // acute angle between the tooth and B's line, degrees
      if (has_field) {
        off = std::abs(std::remainder(std::atan2(v.y, v.x) - b_angle, kPi)) * 180 / kPi;
      }
      if (off > kToothMaxOffFieldDeg) continue;  // it would run along the perimeters above
      const bool along = off <= kToothAlongFieldDeg;
      near.push_back({along, along ? d : off, pi, k});
    }
  std::sort(near.begin(), near.end(), [](const Candidate& a, const Candidate& b) {
    return a.along != b.along ? a.along : a.key < b.key;
  });
  // First a tooth that crosses the perimeters above steeply; then a shorter one, out to
  // 3/4 and 1/2 of the way (the next round tries what it leaves from elsewhere); failing
  // that, one that runs along a perimeter (d_max is a hard limit; the steep crossings are
  // a share, >= 95%).
  struct Try {
    double reach;
    bool allow_grazing;
  };
  for (const Try t : {Try{1.0, false}, Try{0.75, false}, Try{0.5, false}, Try{1.0, true}}) {
    int tried = 0;
    for (const Candidate& c : near) {
      if (tried++ == kCandidates) break;
      const Vec2d p = paths[c.path][c.k], to = p + (tip - p) * t.reach;
      if (t.reach < 1 && norm(to - p) < base) continue;
      if (try_tooth(in, paths[c.path], c.k, to, base, t.allow_grazing, dist, r, teeth_out)) return true;
    }
  }
  return false;
}

// The connected pieces (4-neighbour) of the cells left uncovered and not yet given up;
// per piece, the cell nearest its centroid (a piece's own cell: a ring's centroid may
// lie outside it).
std::vector<size_t> gap_centres(const geo::RasterGrid& g, const std::vector<uint8_t>& open) {
  std::vector<uint8_t> seen(open.size(), 0);
  std::vector<size_t> centres, piece, stack;
  for (size_t s = 0; s < open.size(); ++s) {
    if (!open[s] || seen[s]) continue;
    piece.clear();
    stack.assign(1, s);
    seen[s] = 1;
    Vec2d sum{0, 0};
    while (!stack.empty()) {
      const size_t c = stack.back();
      stack.pop_back();
      piece.push_back(c);
      sum = sum + g.center(c);
      const int x = int(c % size_t(g.nx)), y = int(c / size_t(g.nx));
      const int nb[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
      for (const auto& q : nb) {
        if (!g.inside(q[0], q[1])) continue;
        const size_t n = g.index(q[0], q[1]);
        if (open[n] && !seen[n]) {
          seen[n] = 1;
          stack.push_back(n);
        }
      }
    }
    const Vec2d m = sum * (1.0 / double(piece.size()));
    size_t best = piece.front();
    for (size_t c : piece)
      if (norm(g.center(c) - m) < norm(g.center(best) - m)) best = c;
    centres.push_back(best);
  }
  return centres;
}

}  // namespace

size_t add_gap_teeth(const GapTeethInput& in, Lines& paths, Lines* teeth_out) {
  const geo::RasterGrid& g = *in.grid;
  const std::vector<uint8_t>& cells = *in.cells;
  if (g.size() == 0 || std::find(cells.begin(), cells.end(), uint8_t(1)) == cells.end()) return 0;
  // Covered: within d_max/2 of a path, and a tenth of a cell (lines exactly d_max apart,
  // as the zigzag's, leave a gap of d_max and take no teeth; a gap is measured on the
  // cells' centres, to 0.02 mm on a 0.2 mm grid).
  const double half = 0.5 * in.d_max + detail::kGapSlackCells * g.cell, half2 = half * half, r = half + g.cell;
  detail::Window box;
  for (size_t c = 0; c < g.size(); ++c)
    if (cells[c]) box.add(g.center(c), r);
  std::vector<float> dist(g.size(), std::numeric_limits<float>::infinity());  // squared
  for (const auto& l : paths) stamp_polyline(g, dist, l, r, box);
  if (in.fixed)
    for (const auto& l : *in.fixed) stamp_polyline(g, dist, l, r, box);
  std::vector<uint8_t> given_up(g.size(), 0), open(g.size(), 0);
  size_t teeth = 0;
  // Each round closes (part of) every gap left; a gap no tooth reaches is given up.
  for (int round = 0; round < 8; ++round) {
    bool any = false;
    for (size_t c = 0; c < g.size(); ++c) {
      open[c] = cells[c] && !given_up[c] && double(dist[c]) > half2;
      any = any || open[c];
    }
    if (!any) break;
    for (size_t c : gap_centres(g, open)) {
      if (double(dist[c]) <= half2) continue;  // closed by a tooth of this round
      if (grow_tooth(in, paths, g.center(c), dist, r, teeth_out)) {
        ++teeth;
      } else {
        // Nothing reaches it: give up the cells around it (d_max/2), not the whole piece.
        const int rr = int(std::ceil(0.5 * in.d_max / g.cell));
        const int cx = int(c % size_t(g.nx)), cy = int(c / size_t(g.nx));
        for (int y = std::max(0, cy - rr); y <= std::min(g.ny - 1, cy + rr); ++y)
          for (int x = std::max(0, cx - rr); x <= std::min(g.nx - 1, cx + rr); ++x) given_up[g.index(x, y)] = 1;
      }
    }
  }
  return teeth;
}

}  // namespace curvy::curvy_phase

#include "curvy/toolpath/bidirectional_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace curvy {

namespace {

struct Seg {
  Vec2d a, b;
};

// Segments of rings simplified to a tolerance, so a staircase of layer steps or
// Clipper's tiny edges do not make the normals jitter.
void add_segments(const geo::ExPolygons& es, std::vector<Seg>& out) {
  for (const auto& e : geo::simplify(es, 0.1)) {
    auto ring = [&](const geo::Path& r) {
      for (size_t k = 0; k < r.size(); ++k) out.push_back({geo::to_vec(r[k]), geo::to_vec(r[(k + 1) % r.size()])});
    };
    ring(e.contour);
    for (const auto& h : e.holes) ring(h);
  }
}

// Buckets of segments for "nearest segment within r" queries.
class SegBuckets {
 public:
  SegBuckets(const std::vector<Seg>& segs, const detail::Grid2& g, double r) : segs_(segs), r_(r) {
    x0_ = g.x0; y0_ = g.y0;
    nx_ = std::max(1, int(std::ceil(g.nx * g.cell / r)) + 1);
    ny_ = std::max(1, int(std::ceil(g.ny * g.cell / r)) + 1);
    b_.resize(size_t(nx_) * size_t(ny_));
    for (uint32_t s = 0; s < segs.size(); ++s) {
      const auto& sg = segs[s];
      int x0 = bx(std::min(sg.a.x, sg.b.x)), x1 = bx(std::max(sg.a.x, sg.b.x));
      int y0 = by(std::min(sg.a.y, sg.b.y)), y1 = by(std::max(sg.a.y, sg.b.y));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) b_[size_t(y) * size_t(nx_) + size_t(x)].push_back(s);
    }
  }
  // Nearest segment to p within r: its index (or -1) and distance.
  int nearest(const Vec2d& p, double& dist) const {
    int best = -1;
    double bd = r_ * r_;
    const int cx = bx(p.x), cy = by(p.y);
    for (int y = std::max(0, cy - 1); y <= std::min(ny_ - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(nx_ - 1, cx + 1); ++x)
        for (uint32_t s : b_[size_t(y) * size_t(nx_) + size_t(x)]) {
          const Seg& sg = segs_[s];
          const Vec2d ab = sg.b - sg.a;
          const double l2 = dot(ab, ab);
          const double t = l2 > 0 ? std::clamp(dot(p - sg.a, ab) / l2, 0.0, 1.0) : 0.0;
          const Vec2d q = sg.a + ab * t;
          const double d2 = dot(p - q, p - q);
          if (d2 < bd) { bd = d2; best = int(s); }
        }
    dist = std::sqrt(bd);
    return best;
  }

 private:
  int bx(double x) const { return std::clamp(int((x - x0_) / r_), 0, nx_ - 1); }
  int by(double y) const { return std::clamp(int((y - y0_) / r_), 0, ny_ - 1); }
  const std::vector<Seg>& segs_;
  double r_, x0_ = 0, y0_ = 0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<uint32_t>> b_;
};

double wrap_pi(double a) {
  a = std::fmod(a, kPi);
  return a < 0 ? a + kPi : a;
}

}  // namespace

BidirectionalField::BidirectionalField(const detail::Grid2& g, const geo::ExPolygons& S, const geo::ExPolygons& E,
                                       const InfillDirections& f, const FieldOptions& opt)
    : g_(g), rep_(opt.representation), a_(g.size(), 0.f), b_(g.size(), 0.f), island_(g.size(), -1) {
  const double tw = std::max(opt.transition_width_mm, g.cell);
  std::vector<uint8_t> in_s = detail::rasterize(g, S);
  for (size_t k = 0; k < E.size(); ++k) {
    const auto m = detail::rasterize(g, geo::ExPolygons{E[k]});
    for (size_t i = 0; i < m.size(); ++i)
      if (m[i]) island_[i] = int(k);
  }
  std::vector<Seg> e_segs, all_segs;
  add_segments(E, e_segs);
  all_segs = e_segs;
  add_segments(S, all_segs);
  const SegBuckets eb(e_segs, g, tw), ab(all_segs, g, tw);
  for (size_t i = 0; i < g.size(); ++i) {
    const int isl = island_[i];
    const double f_rad = isl >= 0 ? (size_t(isl) < f.per_island_rad.size() ? f.per_island_rad[size_t(isl)] : f.fallback_rad) : f.c_rad;
    const double d_rad = f_rad + kPi / 2;  // d ⊥ f
    // Cells just outside S keep a value too, so bilinear reads at the rim are sane.
    double dist = 0;
    const int s = isl >= 0 ? eb.nearest(g.center(i), dist) : ab.nearest(g.center(i), dist);
    const std::vector<Seg>& segs = isl >= 0 ? e_segs : all_segs;
    double t = 1;  // 0 on the boundary, 1 in O^i
    double n_rad = d_rad;
    if (s >= 0) {
      const Vec2d ab_ = segs[size_t(s)].b - segs[size_t(s)].a;
      n_rad = std::atan2(ab_.y, ab_.x) + kPi / 2;  // the boundary normal's line
      t = std::clamp(dist / tw, 0.0, 1.0);
    }
    if (!in_s[i] && s < 0) t = 1;
    if (rep_ == FieldRepresentation::DoubledAngle) {
      a_[i] = float((1 - t) * std::cos(2 * n_rad) + t * std::cos(2 * d_rad));
      b_[i] = float((1 - t) * std::sin(2 * n_rad) + t * std::sin(2 * d_rad));
    } else {
      // θ from Γ = f, in [0, π); d is at θ = π/2 exactly.
      const double th_n = wrap_pi(n_rad - f_rad), th_d = kPi / 2;
      a_[i] = float((1 - t) * th_n + t * th_d);
      b_[i] = float(f_rad);
    }
  }
}

Vec2d BidirectionalField::direction(const Vec2d& p, double* strength) const {
  const double a = detail::sample_bilinear(g_, a_, p), b = detail::sample_bilinear(g_, b_, p);
  double phi, st = 1;
  if (rep_ == FieldRepresentation::DoubledAngle) {
    st = std::min(1.0, std::hypot(a, b));
    phi = 0.5 * std::atan2(b, a);
  } else {
    phi = b + a;
  }
  if (strength) *strength = st;
  return {std::cos(phi), std::sin(phi)};
}

double BidirectionalField::cell_angle(size_t i) const {
  if (rep_ == FieldRepresentation::DoubledAngle) return wrap_pi(0.5 * std::atan2(b_[i], a_[i]));
  return wrap_pi(double(b_[i]) + double(a_[i]));
}

InfillDirections infill_directions(const geo::ExPolygons& E, const std::vector<geo::Path>& object_lines,
                                   double fallback_rad, double c_rad) {
  InfillDirections out;
  out.fallback_rad = fallback_rad;
  out.c_rad = c_rad;
  std::vector<double> cx(E.size(), 0), sy(E.size(), 0);
  double tcx = 0, tsy = 0;
  std::vector<geo::BBox2> boxes;
  for (const auto& e : E) boxes.push_back(geo::bbox(e));
  for (const auto& line : object_lines)
    for (size_t k = 0; k + 1 < line.size(); ++k) {
      const Vec2d a = geo::to_vec(line[k]), b = geo::to_vec(line[k + 1]);
      const double len = norm(b - a);
      if (len < 1e-6) continue;
      const double phi = std::atan2(b.y - a.y, b.x - a.x);
      const geo::Point mid{(line[k].X + line[k + 1].X) / 2, (line[k].Y + line[k + 1].Y) / 2};
      for (size_t i = 0; i < E.size(); ++i) {
        if (mid.X < boxes[i].min_x || mid.X > boxes[i].max_x || mid.Y < boxes[i].min_y || mid.Y > boxes[i].max_y) continue;
        if (!geo::contains(E[i], mid)) continue;
        cx[i] += len * std::cos(2 * phi);
        sy[i] += len * std::sin(2 * phi);
        tcx += len * std::cos(2 * phi);
        tsy += len * std::sin(2 * phi);
        break;
      }
    }
  const double layer = std::hypot(tcx, tsy) > 1e-9 ? wrap_pi(0.5 * std::atan2(tsy, tcx)) : fallback_rad;
  out.fallback_rad = layer;
  for (size_t i = 0; i < E.size(); ++i)
    out.per_island_rad.push_back(std::hypot(cx[i], sy[i]) > 1e-9 ? wrap_pi(0.5 * std::atan2(sy[i], cx[i])) : layer);
  return out;
}

}  // namespace curvy

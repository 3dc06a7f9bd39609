#include "curvy/toolpath/bidirectional_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "curvy/geometry/bucket_grid.hpp"

namespace curvy {

namespace {

struct Seg {
  Vec2d a, b;
};

// Segments of rings simplified to a tolerance, so a staircase of layer steps or
// Clipper's tiny edges do not make the normals jitter.
void add_segments(const geo::ExPolygons& es, std::vector<Seg>& out) {
  for (const auto& e : geo::simplify(es, 0.05)) {
    auto ring = [&](const geo::Path& r) {
      for (size_t k = 0; k < r.size(); ++k) out.push_back({geo::to_vec(r[k]), geo::to_vec(r[(k + 1) % r.size()])});
    };
    ring(e.contour);
    for (const auto& h : e.holes) ring(h);
  }
}

// Segments for "nearest segment within r" queries: a geo::BucketGrid of r cells listing each
// segment in every cell of its box.
class SegBuckets {
 public:
  SegBuckets(const std::vector<Seg>& segs, const geo::RasterGrid& g, double r)
      : segs_(segs), r_(r),
        b_({g.x0, g.y0}, r, int(std::ceil(g.nx * g.cell / r)) + 1, int(std::ceil(g.ny * g.cell / r)) + 1) {
    for (uint32_t s = 0; s < segs.size(); ++s) {
      const auto& sg = segs[s];
      b_.add(s, {std::min(sg.a.x, sg.b.x), std::min(sg.a.y, sg.b.y)}, {std::max(sg.a.x, sg.b.x), std::max(sg.a.y, sg.b.y)});
    }
  }
  // Nearest segment to p within r: its index (or -1) and distance.
  int nearest(const Vec2d& p, double& dist) const {
    int best = -1;
    double bd = r_ * r_;
    const int cx = b_.cx(p.x), cy = b_.cy(p.y);
    b_.visit_cells(cx - 1, cx + 1, cy - 1, cy + 1, [&](uint32_t s) {
      const Seg& sg = segs_[s];
      const Vec2d ab = sg.b - sg.a;
      const double l2 = dot(ab, ab);
      const double t = l2 > 0 ? std::clamp(dot(p - sg.a, ab) / l2, 0.0, 1.0) : 0.0;
      const Vec2d q = sg.a + ab * t;
      const double d2 = dot(p - q, p - q);
      if (d2 < bd) { bd = d2; best = int(s); }
    });
    dist = std::sqrt(bd);
    return best;
  }

 private:
  const std::vector<Seg>& segs_;
  double r_;
  geo::BucketGrid<> b_;
};

// Width of the band of ∂S^i normals in C^i (mm).
constexpr double kSBandMm = 0.6;

double wrap_pi(double a) {
  a = std::fmod(a, kPi);
  return a < 0 ? a + kPi : a;
}

}  // namespace

BidirectionalField::BidirectionalField(const geo::RasterGrid& g, const geo::ExPolygons& S, const geo::ExPolygons& E,
                                       const InfillDirections& f, const FieldOptions& opt)
    : g_(g), rep_(opt.representation), a_(g.size(), 0.f), b_(g.size(), 0.f), island_(g.size(), -1) {
  const double tw = std::max(opt.transition_width_mm, g.cell);
  island_ = geo::rasterize_labels(g, E);
  std::vector<Seg> e_segs, s_segs;
  add_segments(E, e_segs);
  add_segments(S, s_segs);
  // In C^i the normals of ∂S^i hold only in a narrow band: deeper in, lines
  // carried from above run on, and a wide band of normals there would turn
  // every line that runs along the edge through a singular point.
  const double tw_s = std::min(tw, kSBandMm);
  const SegBuckets eb(e_segs, g, tw), sb(s_segs, g, tw_s);
  auto normal_of = [](const Seg& sg) { const Vec2d v = sg.b - sg.a; return std::atan2(v.y, v.x) + kPi / 2; };
  auto lerp_dir = [&](double& a, double& b, double line_rad, double t) {
    if (rep_ == FieldRepresentation::DoubledAngle) {
      a = (1 - t) * std::cos(2 * line_rad) + t * a;
      b = (1 - t) * std::sin(2 * line_rad) + t * b;
    } else {
      a = (1 - t) * line_rad + t * a;  // θ from Γ; b keeps Γ
    }
  };
  // The cells within kNearCells of S^i: the only ones a streamline's step (inside S^i
  // shrunk by w/2, a step of at most a cell or two beyond it) samples bilinearly.
  constexpr int kNearCells = 4;
  std::vector<uint8_t> near_s = geo::rasterize(g, S);
  {  // dilation by kNearCells, rows then columns: a cell is near if a set cell of its row
     // (then column) lies within kNearCells, by a running count over a window of 2·kNearCells + 1
    std::vector<uint8_t> out(near_s.size(), 0);
    auto dilate_line = [&](const std::vector<uint8_t>& in, int n, auto&& at) {
      int count = 0;  // set cells in [i − kNearCells, i + kNearCells]
      for (int i = 0; i < std::min(n, kNearCells); ++i) count += in[at(i)];
      for (int i = 0; i < n; ++i) {
        if (i + kNearCells < n) count += in[at(i + kNearCells)];
        if (i - kNearCells - 1 >= 0) count -= in[at(i - kNearCells - 1)];
        out[at(i)] = count > 0;
      }
    };
    for (int y = 0; y < g.ny; ++y) dilate_line(near_s, g.nx, [&](int x) { return g.index(x, y); });
    near_s.swap(out);
    for (int x = 0; x < g.nx; ++x) dilate_line(near_s, g.ny, [&](int y) { return g.index(x, y); });
    near_s.swap(out);
  }
  geo::RasterGrid cg;
  std::vector<float> c_field[2];
  // The doubled-angle vectors are the same for every cell of an island (d) and for every
  // cell nearest one segment (its normal): made once here, not per cell or per pass.
  const bool doubled = rep_ == FieldRepresentation::DoubledAngle;
  std::vector<Vec2d> d_vec, e_vec, s_vec;
  if (doubled) {
    const auto dv = [](double rad) { return Vec2d{std::cos(2 * rad), std::sin(2 * rad)}; };
    for (size_t k = 0; k < E.size(); ++k)
      d_vec.push_back(dv((k < f.per_island_rad.size() ? f.per_island_rad[k] : f.fallback_rad) + kPi / 2));
    d_vec.push_back(dv(f.c_rad + kPi / 2));  // C^i
    for (const Seg& sg : e_segs) e_vec.push_back(dv(normal_of(sg)));
    for (const Seg& sg : s_segs) s_vec.push_back(dv(normal_of(sg)));
  }
  const auto lerp_vec = [](double& a, double& b, const Vec2d& v, double t) {
    a = (1 - t) * v.x + t * a;
    b = (1 - t) * v.y + t * b;
  };
  for (const bool e_pass : {true, false}) {
    if (!e_pass) {
  // The field over C^i (S^i \ T^{i+1}): lines that leave E^i must run on into
  // C^i ("extend the streamlines towards C^i", Sec. 3.4.1). The paper blends
  // the normals of ∂E^i and ∂S^i; we take the smoothest field that matches the
  // normals of ∂E^i on E^i (Dirichlet) and is free along ∂S^i (Neumann): a
  // Laplace equation on the doubled-angle vector (geometry-central's smoothest
  // line field, on a grid), by Gauss-Seidel on a grid 4x coarser, read
  // bilinearly. The normals of ∂S^i then hold only in a narrow band at the
  // edge: as Dirichlet values they met the E normals at right angles in the
  // middle of C (a singular band that broke every line, seen on a tilted
  // cube). Without E on the layer C keeps d of the constant infill angle (its
  // lines all come from above).
  if (!E.empty() && !S.empty()) {
    constexpr int K = 4;
    cg = g;
    cg.cell = g.cell * K;
    cg.nx = (g.nx + K - 1) / K;
    cg.ny = (g.ny + K - 1) / K;
    const std::vector<uint8_t> in_s = geo::rasterize(cg, S);
    std::vector<float> ca(cg.size(), 0.f), cb(cg.size(), 0.f);
    std::vector<int> ne(cg.size(), 0);
    std::vector<uint8_t> state(cg.size(), 0);  // 0 outside, 1 free, 2 fixed
    // Dirichlet: the mean of E's own field over the fine E cells of a coarse cell.
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        const size_t i = g.index(x, y);
        if (island_[i] < 0) continue;
        const size_t ci = cg.index(x / K, y / K);
        ca[ci] += a_[i];
        cb[ci] += b_[i];
        ne[ci]++;
      }
    const double dc = f.c_rad + kPi / 2;
    for (size_t ci = 0; ci < cg.size(); ++ci) {
      if (ne[ci]) {
        ca[ci] /= float(ne[ci]);
        cb[ci] /= float(ne[ci]);
        state[ci] = 2;
      } else if (in_s[ci]) {
        ca[ci] = float(rep_ == FieldRepresentation::DoubledAngle ? std::cos(2 * dc) : kPi / 2);
        cb[ci] = float(rep_ == FieldRepresentation::DoubledAngle ? std::sin(2 * dc) : f.c_rad);
        state[ci] = 1;
      }
    }
    // Start from the nearest fixed value (so a few sweeps suffice), then relax.
    {
      std::vector<uint8_t> fixed(cg.size());
      for (size_t ci = 0; ci < cg.size(); ++ci) fixed[ci] = state[ci] == 2;
      std::vector<float> ia = ca, ib = cb;
      if (geo::extend_nearest(cg, ia, fixed) && geo::extend_nearest(cg, ib, fixed))
        for (size_t ci = 0; ci < cg.size(); ++ci)
          if (state[ci] == 1) { ca[ci] = ia[ci]; cb[ci] = ib[ci]; }
    }
    // Gauss-Seidel over the free cells, row-major forth and back: each free cell's
    // neighbours inside (not outside) listed once, as the sweeps never change which those are.
    struct FreeCell {
      uint32_t ci;
      uint32_t nb[4];
      uint32_t n;
    };
    std::vector<FreeCell> free_cells;
    for (int y = 0; y < cg.ny; ++y)
      for (int x = 0; x < cg.nx; ++x) {
        const size_t ci = cg.index(x, y);
        if (state[ci] != 1) continue;
        FreeCell fc{uint32_t(ci), {0, 0, 0, 0}, 0};
        const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& d : nb) {
          if (!cg.inside(x + d[0], y + d[1])) continue;
          const size_t j = cg.index(x + d[0], y + d[1]);
          if (state[j]) fc.nb[fc.n++] = uint32_t(j);
        }
        if (fc.n) free_cells.push_back(fc);
      }
    auto relax = [&](const FreeCell& fc) {
      double sa = 0, sbv = 0;
      for (uint32_t k = 0; k < fc.n; ++k) {
        sa += ca[fc.nb[k]];
        sbv += cb[fc.nb[k]];
      }
      ca[fc.ci] = float(sa / fc.n);
      cb[fc.ci] = float(sbv / fc.n);
    };
    for (int sweep = 0; sweep < 60; ++sweep) {
      if (sweep % 2 == 0)
        for (const FreeCell& fc : free_cells) relax(fc);
      else
        for (size_t k = free_cells.size(); k-- > 0;) relax(free_cells[k]);
    }
    std::vector<uint8_t> known(cg.size());
    for (size_t ci = 0; ci < cg.size(); ++ci) known[ci] = state[ci] != 0;
    geo::extend_nearest(cg, ca, known);
    geo::extend_nearest(cg, cb, known);
    c_field[0] = std::move(ca);
    c_field[1] = std::move(cb);
  }
    }
  for (size_t i = 0; i < g.size(); ++i) {
    const int isl = island_[i];
    if ((isl >= 0) != e_pass) continue;
    if (isl < 0 && !near_s[i]) continue;  // far outside S^i: read by nothing (a_, b_ stay 0)
    const Vec2d c = g.center(i);
    if (doubled) {
      // The same as below with the vectors made above.
      const Vec2d& d0 = d_vec[isl >= 0 ? std::min(size_t(isl), E.size()) : E.size()];
      double a = d0.x, b = d0.y, dist = 0;
      if (isl >= 0) {
        const int se = eb.nearest(c, dist);
        if (se >= 0) lerp_vec(a, b, e_vec[size_t(se)], std::clamp(dist / tw, 0.0, 1.0));
      } else if (!c_field[0].empty()) {
        a = geo::sample_bilinear(cg, c_field[0], c);
        b = geo::sample_bilinear(cg, c_field[1], c);
        const int ss = opt.s_normal_band ? sb.nearest(c, dist) : -1;
        if (ss >= 0) lerp_vec(a, b, s_vec[size_t(ss)], std::clamp(dist / tw_s, 0.0, 1.0));
      }
      a_[i] = float(a);
      b_[i] = float(b);
      continue;
    }
    const double f_rad = isl >= 0 ? (size_t(isl) < f.per_island_rad.size() ? f.per_island_rad[size_t(isl)] : f.fallback_rad) : f.c_rad;
    const double d_rad = f_rad + kPi / 2;  // d ⊥ f
    // Start from d (O^i, and the inside of C^i), then blend in the normals:
    // of ∂E^i over the transition band, and in C^i of ∂S^i over a narrow band.
    double a, b;
    if (rep_ == FieldRepresentation::DoubledAngle) {
      a = std::cos(2 * d_rad);
      b = std::sin(2 * d_rad);
    } else {
      a = kPi / 2;  // θ of d from Γ = f
      b = f_rad;
    }
    auto theta = [&](double line_rad) { return rep_ == FieldRepresentation::DoubledAngle ? line_rad : wrap_pi(line_rad - f_rad); };
    double dist = 0;
    if (isl >= 0) {
      const int se = eb.nearest(c, dist);
      if (se >= 0) lerp_dir(a, b, theta(normal_of(e_segs[size_t(se)])), std::clamp(dist / tw, 0.0, 1.0));
    } else if (!c_field[0].empty()) {
      // C^i: the smooth extension of E's field and ∂S^i's normals (below), then the band of ∂S^i.
      const double ca = geo::sample_bilinear(cg, c_field[0], c), cb = geo::sample_bilinear(cg, c_field[1], c);
      a = ca;
      if (rep_ == FieldRepresentation::DoubledAngle) b = cb;
      const int ss = opt.s_normal_band ? sb.nearest(c, dist) : -1;
      if (ss >= 0) lerp_dir(a, b, theta(normal_of(s_segs[size_t(ss)])), std::clamp(dist / tw_s, 0.0, 1.0));
    }
    a_[i] = float(a);
    b_[i] = float(b);
  }
  }
}

Vec2d BidirectionalField::direction(const Vec2d& p, double* strength) const {
  const double a = geo::sample_bilinear(g_, a_, p), b = geo::sample_bilinear(g_, b_, p);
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

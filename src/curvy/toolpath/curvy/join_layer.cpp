// Phase 3 of the curvy pattern (layer_state.hpp): one layer's lines joined into paths
// (Sec. 3.4.3 "Toolpath Generation"), cut where they graze a perimeter, and ordered per
// island with the interface and the thin parts.
#include <algorithm>
#include <cmath>
#include <iterator>

#include "curvy/geometry/raster_grid.hpp"
#include "curvy/path/path_helpers.hpp"
#include "curvy/toolpath/curvy/gap_teeth.hpp"
#include "curvy/toolpath/curvy/layer_state.hpp"
#include "curvy/toolpath/detail/layer_parts.hpp"

namespace curvy::curvy_phase {

namespace {

// Laplacian smoothing of a path as printed (after Botsch et al., as the paper smooths the
// junctions, Sec. 3.4.3): resampled at kSmoothStepMm, kSmoothPasses passes, the ends fixed; a
// point moves only where it stays a cell inside the line domain, and never within
// kSmoothClearRatio contact radii of a perimeter of the object layers this one carries (the
// crossings stay as placed).
constexpr double kSmoothStepMm = 0.2;
// 16 passes (a reach of about 0.8 mm): measured on the 17 shared models with the stripes
// placement against 4, 12 and 30, the support's print time 3-9% below 4 passes' (the printer
// slows less for the lattice-scale wiggles of the level sets), crossings unchanged; 30 gains
// 1-2% more and starts to pull lines off the perimeters (mushroom 4.8 -> 5.2% unsupported).
constexpr int kSmoothPasses = 16;
constexpr double kSmoothClearRatio = 2.0;
// Then a stronger smoothing (implicit_far_smoothing) of the points farther than kSmoothFarMm
// from every perimeter the layer carries and not under the object (E^i_free): there no
// crossing and no gap under the object is at stake (what lies there carries more support),
// and the lattice-scale wiggles of the level sets only slow the printer down. λ = 20 smooths
// about as much as 64 more explicit passes (the two filters' half-power frequencies meet at
// λ ≈ 23), which measured on the 17 shared models (Q = 0, d_max 2, no interface) against
// none: support print time up to 3.9% lower and material 0.3-6.3% lower (mushroom, with its
// tall columns under the cap, most), crossings, unsupported spans, the analyser's widest gap
// and the spacing between support paths (p5/p50/p95) unchanged. The implicit solve gives the
// same figures within 1% at less than half the 64 passes' cost (the gazebo's support
// pattern 0.82 -> 0.72 s, 0.64 s without either). λ = 40 and 80 cut material to
// 0.80-0.95x the zigzag's by pulling the lines apart (the mushroom's median spacing 2.1 ->
// 2.4 mm at 80): more than smoothing.
constexpr double kSmoothFarLambda = 20;
constexpr double kSmoothFarMm = 2.0;
// The far smoothing, implicit (Desbrun et al. 1999, "implicit fairing"): on each run of
// consecutive points not held, the points x solve (1 + 2λ)·x_k − λ·(x_{k−1} + x_{k+1}) = r_k
// with the held points (and the path's ends) beside the run fixed: one tridiagonal solve
// (Thomas) per run and coordinate, where explicit passes would need about λ of them for the
// same reach. A point the solve takes out of the deep inside of the line domain is held
// where it was and its run solved again (kFarRounds rounds; then it keeps its place).
constexpr int kFarRounds = 3;
template <class DeepInside>
void implicit_far_smoothing(std::vector<Vec2d>& r, const std::vector<uint8_t>& held, DeepInside&& deep_inside) {
  constexpr double lambda = kSmoothFarLambda;
  if (r.size() < 3) return;
  std::vector<uint8_t> hold = held;  // and, once solved, the runs' points (their values final)
  std::vector<double> c;             // the forward sweep's modified super-diagonal
  std::vector<Vec2d> d, x;
  const double diag = 1 + 2 * lambda;
  for (int round = 0; round < kFarRounds; ++round) {
    bool again = false;
    for (size_t k = 1; k + 1 < r.size();) {
      if (hold[k]) { ++k; continue; }
      const size_t a = k;
      while (k + 1 < r.size() && !hold[k]) ++k;
      const size_t n = k - a;  // the run a .. k-1, between r[a-1] and r[k], both fixed
      c.resize(n);
      d.resize(n);
      for (size_t i = 0; i < n; ++i) {
        Vec2d rhs = r[a + i];
        if (i == 0) rhs = rhs + r[a - 1] * lambda;
        if (i + 1 == n) rhs = rhs + r[a + n] * lambda;
        const double den = diag + (i ? lambda * c[i - 1] : 0.0);
        c[i] = -lambda / den;
        d[i] = (rhs + (i ? d[i - 1] * lambda : Vec2d{0, 0})) * (1 / den);
      }
      x.resize(n);
      for (size_t i = n; i-- > 0;) x[i] = d[i] - (i + 1 < n ? x[i + 1] * c[i] : Vec2d{0, 0});
      bool out = false;
      for (size_t i = 0; i < n; ++i)
        if (!deep_inside(x[i])) {
          hold[a + i] = 1;  // stays where it is; the run is solved again around it
          out = true;
        }
      if (out && round + 1 < kFarRounds) {
        again = true;
        continue;
      }
      for (size_t i = 0; i < n; ++i) {
        if (!hold[a + i]) r[a + i] = x[i];
        hold[a + i] = 1;
      }
    }
    if (!again) break;
  }
}

// `deep`: per cell of p.g, 0 not yet asked, 1 deep inside, 2 not (shared by the layer's paths).
void smooth_path(std::vector<Vec2d>& pts, const LayerFields& p, const geo::PolylineSegments& perimeters, double clear_mm,
                 std::vector<uint8_t>& deep) {
  if (pts.size() < 3 || p.g.size() == 0) return;
  std::vector<Vec2d> r{pts.front()};
  for (size_t k = 1; k < pts.size(); ++k) {
    const Vec2d a = pts[k - 1], b = pts[k];
    const int m = std::max(1, int(std::ceil(norm(b - a) / kSmoothStepMm)));
    for (int j = 1; j <= m; ++j) r.push_back(a + (b - a) * (double(j) / m));
  }
  auto deep_inside = [&](const Vec2d& q) {
    int ix = 0, iy = 0;
    if (!p.g.locate(q, ix, iy)) return false;
    uint8_t& known = deep[p.g.index(ix, iy)];
    if (known == 0) known = geo::near_outside(p.g, p.dom, p.g.center(ix, iy), 1) ? 2 : 1;
    return known == 1;
  };
  // Per point: within clear_mm of a perimeter (held in every pass), within kSmoothFarMm or
  // under the object (in E^i_free, where the gap is measured: held in the far smoothing). The
  // callback returns bool: the visit stops once both hold.
  std::vector<uint8_t> fixed(r.size(), 0), held(r.size(), 0);
  for (size_t k = 1; k + 1 < r.size(); ++k) {
    int ix = 0, iy = 0;
    if (p.g.locate(r[k], ix, iy) && !p.in_free.empty() && p.in_free[p.g.index(ix, iy)]) held[k] = 1;
  }
  if (!perimeters.empty())
    for (size_t k = 1; k + 1 < r.size(); ++k)
      perimeters.grid.visit(r[k], r[k], std::max(clear_mm, kSmoothFarMm), [&](uint32_t id) -> bool {
        const auto& sg = perimeters.segments[id];
        const double d = geo::segment_distance(r[k], r[k], sg.a, sg.b);
        if (d < clear_mm) fixed[k] = 1;
        if (d < kSmoothFarMm) held[k] = 1;
        return fixed[k] && held[k];
      });
  std::vector<Vec2d> next = r;
  for (int pass = 0; pass < kSmoothPasses; ++pass) {
    for (size_t k = 1; k + 1 < r.size(); ++k) {
      const Vec2d q = r[k] * 0.5 + (r[k - 1] + r[k + 1]) * 0.25;
      next[k] = !fixed[k] && deep_inside(q) ? q : r[k];
    }
    std::swap(r, next);
  }
  implicit_far_smoothing(r, held, deep_inside);
  pts = std::move(r);
}

// Corners rounded (the paper's smoothed junctions, Sec. 3.4.3, where the Laplacian above
// leaves them: at the rim of the line domain and near the perimeters above, which hold
// every point). A printer slows to its jerk limit at a sharp corner and accelerates again;
// along an arc it keeps more of its speed. Each corner of the path (as simplified to
// kPrintToleranceMm) that turns by kFilletMinTurnDeg or more becomes an arc of radius
// kFilletRadiusMm, or half that where the larger one does not fit (less where the
// segments beside it are short), if the arc stays in the line domain and crosses no
// perimeter above within contact reach at less than geo::kSteepCrossingDeg (an arc under a
// perimeter would run along it there: the crossings stay as placed). The arc lies inside
// the turn: the path only moves off the rim.
// The arc departs from the corner by at most kFilletMaxDepartMm (half a bead): at a
// hairpin the tangent points would otherwise run far back along the legs and leave the
// tip's area bare.
constexpr double kFilletRadiusMm = 0.5, kFilletMinTurnDeg = 30.0, kFilletStepDeg = 10.0, kFilletMaxDepartMm = 0.25;

struct FilletRoom {
  const geo::PolylineSegments& rim;  // the line domain's rings (S^i shrunk by w/2)
  Vec2d lo, hi;                      // a box around every ring
  const geo::PolylineSegments& perimeters;
  double contact_mm;
  // Whether q lies inside the rings: crossings of the ray to the nearest side of the box
  // (even-odd, a ring's edge counted where it spans q's other coordinate half-open).
  bool inside(Vec2d q) const {
    const double dx[4] = {hi.x - q.x, q.x - lo.x, hi.y - q.y, q.y - lo.y};
    const int k = int(std::min_element(dx, dx + 4) - dx);
    const bool along_x = k < 2;
    const double sign = (k == 0 || k == 2) ? 1.0 : -1.0;
    const Vec2d end = along_x ? Vec2d{q.x + sign * (dx[k] + 1), q.y} : Vec2d{q.x, q.y + sign * (dx[k] + 1)};
    bool in = false;
    rim.grid.visit(q, end, 0.0, [&](uint32_t id) {
      const auto& sg = rim.segments[id];
      // In the ray's frame: u along it, w across.
      const double au = along_x ? sg.a.x : sg.a.y, bu = along_x ? sg.b.x : sg.b.y;
      const double aw = along_x ? sg.a.y : sg.a.x, bw = along_x ? sg.b.y : sg.b.x;
      const double qu = along_x ? q.x : q.y, qw = along_x ? q.y : q.x;
      if ((aw > qw) == (bw > qw)) return;
      const double u = au + (qw - aw) * (bu - au) / (bw - aw);
      if ((u - qu) * sign > 0) in = !in;
    });
    return in;
  }
  // Whether a-b crosses the rim (touching it does not count: an arc that starts on the
  // path, inside, and crosses no ring stays inside).
  bool crosses_rim(Vec2d a, Vec2d b) const {
    bool hit = false;
    rim.grid.visit(a, b, 0.0, [&](uint32_t id) { return hit = segments_cross(a, b, rim.segments[id].a, rim.segments[id].b); });
    return hit;
  }
};

// The arc (radius at most r_mm) rounding the corner b, whose segments leave it along the
// unit directions u and v, la and lc long, with interior angle phi, and in `t` how far
// from b along them it starts and ends; false when it does not fit the room.
bool corner_arc(const FilletRoom& room, Vec2d b, Vec2d u, Vec2d v, double la, double lc, double phi, double r_mm,
                std::vector<Vec2d>& arc, double& t) {
  const double half = phi / 2, turn = kPi - phi;
  // The arc's middle lies t·(1 − sin(φ/2)) / cos(φ/2) from the corner.
  const double depart_per_t = (1 - std::sin(half)) / std::cos(half);
  t = std::min({r_mm / std::tan(half), 0.45 * std::min(la, lc), kFilletMaxDepartMm / std::max(depart_per_t, 1e-9)});
  const double r = t * std::tan(half);
  const Vec2d t1 = b + u * t, t2 = b + v * t;
  const Vec2d o = b + (u + v) * (r / (norm(u + v) * std::sin(half)));
  const int n = std::max(2, int(std::ceil(turn / deg_to_rad(kFilletStepDeg))));
  const double a0 = std::atan2(t1.y - o.y, t1.x - o.x);
  const double da = std::remainder(std::atan2(t2.y - o.y, t2.x - o.x) - a0, 2 * kPi);
  arc.clear();
  // Inside the turn lies inside the domain where the path meets its rim at a convex
  // corner, outside at a reflex one: the arc's middle tells.
  const double mid = a0 + da / 2;
  if (!room.inside(o + Vec2d{std::cos(mid), std::sin(mid)} * r)) return false;
  for (int m = 0; m <= n; ++m) {
    const double a = a0 + da * double(m) / n;
    arc.push_back(o + Vec2d{std::cos(a), std::sin(a)} * r);
    if (m == 0) continue;
    const Vec2d prev = arc[arc.size() - 2];
    if (room.crosses_rim(prev, arc.back()) || detail::grazes_perimeter(room.perimeters, prev, arc.back(), room.contact_mm))
      return false;
  }
  return true;
}

// The indices into pts of the path's corners (its points that simplify_polyline keeps at
// kPrintToleranceMm), in order.
std::vector<size_t> corner_indices(const std::vector<Vec2d>& pts) {
  geo::Path gp;
  std::vector<size_t> of;  // gp[j] is pts[of[j]]
  for (size_t k = 0; k < pts.size(); ++k) {
    const geo::Point q = geo::to_point(pts[k]);
    if (!gp.empty() && gp.back() == q) continue;
    gp.push_back(q);
    of.push_back(k);
  }
  std::vector<size_t> out;
  size_t j = 0;
  for (const geo::Point& q : geo::simplify_polyline(gp, kPrintToleranceMm)) {
    while (j < gp.size() && gp[j] != q) ++j;
    if (j == gp.size()) break;
    out.push_back(of[j]);
  }
  return out;
}

void fillet_corners(std::vector<Vec2d>& pts, const FilletRoom& room) {
  if (pts.size() < 3) return;
  const std::vector<size_t> c = corner_indices(pts);
  if (c.size() < 3) return;
  std::vector<double> at(pts.size(), 0);  // arc length along pts
  for (size_t k = 1; k < pts.size(); ++k) at[k] = at[k - 1] + norm(pts[k] - pts[k - 1]);
  // Each rounded corner's window of arc length, and its arc; in order along the path.
  struct Round {
    double from, to;
    std::vector<Vec2d> arc;
  };
  std::vector<Round> rounds;
  std::vector<Vec2d> arc;
  for (size_t k = 1; k + 1 < c.size(); ++k) {
    const Vec2d b = pts[c[k]], ab = pts[c[k - 1]] - b, cb = pts[c[k + 1]] - b;
    const double la = norm(ab), lc = norm(cb);
    if (la < 1e-9 || lc < 1e-9) continue;
    const Vec2d u = ab * (1 / la), v = cb * (1 / lc);
    const double phi = std::acos(std::clamp(dot(u, v), -1.0, 1.0));  // the interior angle
    if (kPi - phi < deg_to_rad(kFilletMinTurnDeg) || phi < 1e-3) continue;
    double t = 0;
    for (const double r : {kFilletRadiusMm, kFilletRadiusMm / 2})
      if (corner_arc(room, b, u, v, la, lc, phi, r, arc, t)) {
        rounds.push_back({at[c[k]] - t, at[c[k]] + t, arc});
        break;
      }
  }
  if (rounds.empty()) return;
  // The path's own points outside the windows (as placed, inside the domain), the arcs in them.
  std::vector<Vec2d> out;
  size_t w = 0;
  bool placed = false;  // rounds[w]'s arc is in out
  for (size_t k = 0; k < pts.size(); ++k) {
    for (; w < rounds.size() && at[k] >= rounds[w].to; ++w, placed = false)
      if (!placed) out.insert(out.end(), rounds[w].arc.begin(), rounds[w].arc.end());
    if (w < rounds.size() && at[k] > rounds[w].from) {
      if (!placed) out.insert(out.end(), rounds[w].arc.begin(), rounds[w].arc.end());
      placed = true;
      continue;
    }
    out.push_back(pts[k]);
  }
  pts = std::move(out);
}

// What bounds a gap under the object besides the joined paths: the one-line paths of the
// parts too thin for a line, and the object's slice below (where nearer than any support,
// it carries the layer above), as rings.
Lines gap_carriers(const LayerFields& p, const SupportLayer& L) {
  Lines out;
  for (const auto& t : p.thin_of)
    for (const ExtrusionPath& e : t) out.push_back(to_lines({e.points}).front());
  auto ring = [&](const geo::Path& loop) {
    if (loop.empty()) return;
    out.push_back(to_lines({loop}).front());
    out.back().push_back(out.back().front());
  };
  for (const auto& e : L.object_under) {
    ring(e.contour);
    for (const auto& h : e.holes) ring(h);
  }
  return out;
}

// The joined paths of one layer as printed.
struct Joined {
  std::vector<geo::Path> paths;  // simplified; those from n_cut on are the uncut paths (below)
  size_t n_cut = 0;
  ConnectResult cr;              // its paths moved into `paths`; connectors kept for pictures
  Lines teeth;                   // add_gap_teeth's, for pictures
};

// The lines joined, then the grazing cut again on the joined paths: the connectors along
// the boundary, and the lines joined to them, can still meet a perimeter side on (a
// connector along a perimeter is refused only where it runs along it for
// keep_clear_contact_mm). An island the cut leaves with nothing gets its paths uncut (a
// small column top whose every line meets a perimeter side on still needs its support):
// they follow the cut ones, from index n_cut on.
Joined join_and_cut(const Setup& su, const Placed& r, const Lines& lines, const ConnectInput& cin, const Lines& carriers,
                    CurvyLayerReport& rep) {
  const LayerFields& p = *r.prep->f;
  Joined j;
  j.cr = connect_streamlines(lines, p.inner, su.copt, cin);
  ConnectResult& cr = j.cr;
  std::vector<std::vector<Vec2d>> uncut;
  rep.paths_joined = cr.paths.size();
  if (su.opt.grazing_min_angle_deg > 0 && !r.prep->perimeters.empty()) {
    uncut = cr.paths;
    const size_t cut = detail::cut_grazing(r.prep->perimeters, r.above.get(), su.gopt, cr.paths);
    rep.grazing_cut += cut;
    if (cut == 0) uncut.clear();
  }
  rep.paths = cr.paths.size();
  rep.connectors_straight = cr.straight;
  rep.connectors_boundary = cr.along_boundary;
  rep.connectors_kept_clear = cr.kept_clear;
  j.n_cut = cr.paths.size();
  std::move(uncut.begin(), uncut.end(), std::back_inserter(cr.paths));
  Lines rings = to_lines(geo::to_paths(p.inner));
  for (auto& l : rings)
    if (!l.empty()) l.push_back(l.front());
  const geo::PolylineSegments rim(std::move(rings));
  const geo::BBox2 rim_box = geo::bbox(p.inner);
  const Vec2d lo{geo::unscaled(rim_box.min_x) - 1, geo::unscaled(rim_box.min_y) - 1};
  const Vec2d hi{geo::unscaled(rim_box.max_x) + 1, geo::unscaled(rim_box.max_y) + 1};
  std::vector<uint8_t> deep(p.g.size(), 0);
  for (auto& pl : cr.paths) {
    smooth_path(pl, p, r.prep->perimeters, kSmoothClearRatio * su.contact_r, deep);
    fillet_corners(pl, FilletRoom{rim, lo, hi, r.prep->perimeters, su.contact_r});
  }
  if (su.opt.gap_teeth && j.n_cut > 0 && !p.inner.empty()) {
    // On the paths as printed (the cut ones), smoothed: a tooth's tip stays where it is put.
    Lines printed(std::make_move_iterator(cr.paths.begin()), std::make_move_iterator(cr.paths.begin() + long(j.n_cut)));
    GapTeethInput in;
    in.grid = &p.g;
    in.dom = &p.dom;
    in.cells = &p.in_free;
    in.field = &p.B;
    in.perimeters = &r.prep->perimeters;
    in.contact_mm = su.contact_r;
    in.fixed = &carriers;
    in.d_max = su.d_max;
    in.w = su.w;
    rep.gap_teeth += add_gap_teeth(in, printed, &j.teeth);
    std::move(printed.begin(), printed.end(), cr.paths.begin());
  }
  for (auto& pl : cr.paths) {
    geo::Path gp;
    for (const auto& v : pl) {
      const geo::Point q = geo::to_point(v);
      if (gp.empty() || gp.back() != q) gp.push_back(q);
    }
    // The lines are traced in steps of h (0.2 mm): as printed, within 0.01 mm of them
    // with as few moves as that allows (a printer's planner stalls on runs of tiny
    // segments; PrusaSlicer's resolution is 0.0125 mm).
    j.paths.push_back(geo::simplify_polyline(gp, kPrintToleranceMm));
  }
  cr.paths.clear();
  return j;
}

// The paths whose first point lies in `island` (or within 0.05 mm of it, for ends on its
// rim), from [from, to) of `paths`, not yet used by another island.
std::vector<size_t> paths_of_island(const geo::ExPolygon& island, const std::vector<geo::Path>& paths, size_t from,
                                    size_t to, std::vector<uint8_t>& used) {
  const geo::BBox2 bb = geo::bbox(island);
  std::vector<size_t> mine;
  geo::ExPolygons grown;  // made once, when needed
  for (size_t k = from; k < to; ++k) {
    if (used[k] || paths[k].size() < 2) continue;
    const geo::Point& a = paths[k].front();
    if (a.X < bb.min_x || a.X > bb.max_x || a.Y < bb.min_y || a.Y > bb.max_y) continue;
    if (!geo::contains(island, a)) {
      if (grown.empty()) grown = geo::offset_ex(geo::ExPolygons{island}, 0.05);
      if (!geo::contains(grown, a)) continue;
    }
    used[k] = 1;
    mine.push_back(k);
  }
  return mine;
}

// `mine` in nearest-neighbour order from `pos`, each path reversed where its far end is nearer.
void append_nearest_first(const std::vector<geo::Path>& paths, const std::vector<size_t>& mine,
                          const ExtrusionPath& style, geo::Point& pos, std::vector<ExtrusionPath>& out) {
  std::vector<uint8_t> taken(mine.size(), 0);
  for (size_t c = 0; c < mine.size(); ++c) {
    size_t best = 0;
    bool rev = false;
    double bd = 1e300;
    for (size_t m = 0; m < mine.size(); ++m) {
      if (taken[m]) continue;
      const auto& pp = paths[mine[m]];
      const double d0 = std::hypot(double(pp.front().X - pos.X), double(pp.front().Y - pos.Y));
      const double d1 = std::hypot(double(pp.back().X - pos.X), double(pp.back().Y - pos.Y));
      if (d0 < bd) { bd = d0; best = m; rev = false; }
      if (d1 < bd) { bd = d1; best = m; rev = true; }
    }
    taken[best] = 1;
    ExtrusionPath e = style;
    e.points = paths[mine[best]];
    if (rev) std::reverse(e.points.begin(), e.points.end());
    pos = e.points.back();
    out.push_back(std::move(e));
  }
}

std::shared_ptr<const CurvyLayerDebug> layer_debug(const Setup& su, Placed& r, const Lines& lines,
                                                   const ConnectInput& cin, ConnectResult& cr, Lines& teeth) {
  const LayerFields& p = *r.prep->f;
  const SupportLayer& L = su.support.layers[r.i];
  auto d = std::make_shared<CurvyLayerDebug>();
  d->index = r.i;
  d->grid = p.g;
  d->D = *r.prep->D;
  d->angle.resize(p.g.size());
  for (size_t c = 0; c < p.g.size(); ++c) d->angle[c] = float(p.B.cell_angle(c));
  d->S = L.S; d->T = L.T_above; d->C = L.C; d->E = L.E;
  d->O = geo::offset_ex(L.E, -su.opt.transition_width_mm);
  d->lines = std::move(r.streamlines);
  d->printed_lines = lines;
  if (cin.keep_clear) d->keep_clear = cin.keep_clear->polylines;
  d->keep_clear_radius_mm = su.copt.keep_clear_radius_mm;
  d->connectors = std::move(cr.connectors);
  d->teeth = std::move(teeth);
  return d;
}

}  // namespace

std::shared_ptr<const LayerState> join_layer(const Setup& su, Placed& r, bool want_debug, bool keep_lines) {
  const CurvyOptions& opt = su.opt;
  const SupportLayer& L = su.support.layers[r.i];
  const LayerFields& p = *r.prep->f;
  const auto [base, top] = support_styles(L, opt.print);
  auto state = std::make_shared<LayerState>();
  state->lines = r.shared;
  state->carry = r.carry;
  state->above = r.above;
  if (keep_lines) state->phase = r.phase;
  const Lines* joined = r.shared.get();
  Lines outside_interface;
  geo::ExPolygons dense;
  if (!L.interface.empty() && !p.inner.empty()) {
    dense = geo::intersection_ex(p.inner, L.interface);
    if (!dense.empty()) {
      outside_interface = to_lines(geo::difference_polylines(to_paths(*joined), dense));
      joined = &outside_interface;
    }
  }
  const Lines& lines = *joined;
  // The perimeters the connectors keep clear of: those of every object layer this one
  // carries (i+1 up to the contact layer t_layer(i)), as the preparing stage collected them.
  ConnectInput cin;
  if (opt.connectors_clear_perimeters) cin.keep_clear = &r.prep->perimeters;
  cin.grid = &p.g;
  cin.under_object = &p.in_e;
  cin.rim = &L.S;
  // Gaps are measured and closed over E^i_free only: a layer without it needs neither.
  const bool has_free = std::find(p.in_free.begin(), p.in_free.end(), uint8_t(1)) != p.in_free.end();
  const Lines carriers = has_free ? gap_carriers(p, L) : Lines{};
  Joined j = join_and_cut(su, r, lines, cin, carriers, r.rep);
  // The widest gap, on the paths as printed (connectors, teeth and the cut included: what
  // `curvy analyze` measures on the G-code), over E^i_free, to the nearer of a support
  // path and the object's slice below. Here, off the serial stage.
  if (!p.inner.empty()) r.rep.e_area_mm2 = p.e_area;
  if (!p.inner.empty() && has_free) {
    Lines printed = to_lines(j.paths);
    printed.insert(printed.end(), carriers.begin(), carriers.end());
    detail::measure_gaps(p.g, p.in_free, printed, su.d_max, opt.cell_mm, r.rep);
  }
  geo::Point pos{0, 0};
  std::vector<uint8_t> used(j.paths.size(), 0);
  auto groups = std::make_shared<std::vector<PathGroup>>();
  for (size_t isl = 0; isl < L.S.size(); ++isl) {
    PathGroup g;
    g.travel_area = {L.S[isl]};
    std::vector<size_t> mine = paths_of_island(L.S[isl], j.paths, 0, j.n_cut, used);
    if (mine.empty()) {
      mine = paths_of_island(L.S[isl], j.paths, j.n_cut, j.paths.size(), used);
      r.rep.paths += mine.size();
    }
    append_nearest_first(j.paths, mine, base, pos, g.paths);
    if (!dense.empty()) append_interface_lines(geo::intersection_ex(dense, p.inner_of[isl]), opt.print, top, pos, g.paths);
    g.paths.insert(g.paths.end(), p.thin_of[isl].begin(), p.thin_of[isl].end());
    if (!g.paths.empty()) groups->push_back(std::move(g));
  }
  if (want_debug && p.g.size() != 0) state->debug = layer_debug(su, r, lines, cin, j.cr, j.teeth);
  state->groups = std::move(groups);
  state->rep = r.rep;
  if (!keep_lines) {  // no later run compares them: only the paths are kept
    state->lines.reset();
    state->carry.reset();
    state->above.reset();
  }
  return state;
}

}  // namespace curvy::curvy_phase

#include "curvy/toolpath/curvy_zigzag.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>

#include <algorithm>
#include <iterator>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "curvy/core/assert.hpp"
#include "curvy/path/path_helpers.hpp"
#include "curvy/toolpath/density.hpp"
#include "curvy/toolpath/detail/grazing_cut.hpp"
#include "curvy/toolpath/detail/layer_parts.hpp"

namespace curvy {

std::vector<geo::Path> object_fill_lines(const LayerToolpaths& layer) {
  std::vector<geo::Path> out;
  for (const auto& g : layer.groups)
    for (const auto& p : g.paths)
      if (p.role == ExtrusionRole::InternalInfill || p.role == ExtrusionRole::SolidInfill ||
          p.role == ExtrusionRole::BridgeInfill || p.role == ExtrusionRole::TopSolidInfill)
        out.push_back(p.points);
  return out;
}

/// The perimeters of an object layer as polylines (mm); loops repeat their first point.
std::vector<std::vector<Vec2d>> object_perimeters(const LayerToolpaths& layer) {
  std::vector<std::vector<Vec2d>> out;
  for (const auto& g : layer.groups)
    for (const auto& p : g.paths)
      if ((p.role == ExtrusionRole::ExternalPerimeter || p.role == ExtrusionRole::Perimeter) && p.points.size() >= 2) {
        std::vector<Vec2d> v;
        v.reserve(p.points.size() + 1);
        for (const auto& q : p.points) v.push_back(geo::to_vec(q));
        if (p.closed) v.push_back(v.front());
        out.push_back(std::move(v));
      }
  return out;
}

CurvyLayerReport CurvyReport::total() const {
  CurvyLayerReport t;
  for (const auto& l : layers) {
    t.lines += l.lines; t.carried += l.carried; t.gap_fill_lines += l.gap_fill_lines;
    t.dropped_short += l.dropped_short; t.paths += l.paths;
    t.connectors_straight += l.connectors_straight; t.connectors_boundary += l.connectors_boundary;
    t.connectors_kept_clear += l.connectors_kept_clear;
    t.paths_joined += l.paths_joined; t.grazing_cut += l.grazing_cut;
    t.zigzag_islands += l.zigzag_islands;
    t.line_length_mm += l.line_length_mm; t.dropped_length_mm += l.dropped_length_mm;
    t.e_area_mm2 += l.e_area_mm2; t.uncovered_mm2 += l.uncovered_mm2;
    t.max_gap_mm = std::max(t.max_gap_mm, l.max_gap_mm);
    t.healed += l.healed;
    for (int k = 0; k < kStopReasons; ++k) t.stops[k] += l.stops[k];
  }
  return t;
}

namespace {
// Shortest gap-filling line kept (see StreamlineOptions::min_fill_length_mm) and
// shortest piece under the object kept after trimming: longer than a bead is
// wide, so it prints as a stroke, and joined into a path it costs no travel.
constexpr double kMinFillMm = 0.5;
}  // namespace

double curvy_d_min(const CurvyOptions& opt) { return std::clamp(opt.d_min_ratio, 0.01, 1.0) * opt.print.d_max_mm; }

StreamlineOptions curvy_streamline_options(const CurvyOptions& opt) {
  StreamlineOptions o;
  o.d_max_mm = opt.print.d_max_mm;
  o.d_min_mm = curvy_d_min(opt);
  o.d_test_ratio = opt.d_test_ratio;
  o.step_mm = std::min(opt.step_mm, 0.25 * o.d_min_mm);
  o.min_length_mm = opt.min_length_mm;
  o.min_fill_length_mm = kMinFillMm;
  o.gap_fill = opt.gap_fill;
  return o;
}

ConnectOptions curvy_connect_options(const CurvyOptions& opt) {
  ConnectOptions o;
  o.method = opt.join;
  o.straight_max_mm = 1.5 * opt.print.d_max_mm;
  o.boundary_max_mm = 3.0 * opt.print.d_max_mm;
  o.carry_only_max_ratio = opt.connector_max_ratio_outside;
  return o;
}

namespace {

using Clock = std::chrono::steady_clock;

// Carried pieces shorter than this are dropped after all (below a line width
// they are dots, not lines).
constexpr double kMinCarriedMm = 0.4;
// Tolerance of the printed support paths to the lines and connectors they follow.
constexpr double kPrintToleranceMm = 0.01;
struct Timer {
  std::atomic<int64_t>& acc;
  Clock::time_point t0 = Clock::now();
  explicit Timer(std::atomic<int64_t>& a) : acc(a) {}
  ~Timer() { acc += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count(); }
};

using Lines = std::vector<std::vector<Vec2d>>;

geo::Paths to_paths(const Lines& lines) {
  geo::Paths out;
  out.reserve(lines.size());
  for (const auto& l : lines) {
    geo::Path p;
    p.reserve(l.size());
    for (const auto& v : l) {
      const geo::Point q = geo::to_point(v);
      if (p.empty() || p.back() != q) p.push_back(q);
    }
    if (p.size() >= 2) out.push_back(std::move(p));
  }
  return out;
}

Lines to_lines(const geo::Paths& paths) {
  Lines out;
  for (const auto& p : paths) {
    std::vector<Vec2d> l;
    for (const auto& q : p) l.push_back(geo::to_vec(q));
    out.push_back(std::move(l));
  }
  return out;
}


// The Q-independent part of one support layer's fields (paper Sec. 3.4.1):
// where line centres go, B^i, the seeds. Kept between runs by the cache.
struct LayerFields {
  size_t i = 0;
  geo::ExPolygons inner;      // S^i shrunk by w/2: where line centres go
  geo::ExPolygons C_inner;    // C^i ∩ inner: where lines from above are carried
  geo::RasterGrid g;
  std::vector<uint8_t> dom, in_e;
  BidirectionalField B;
  std::vector<Vec2d> seeds;
  double e_area = 0;
  // Per island of S^i: its part of `inner`, and the one-line paths of its parts too thin
  // for a line (append_thin_support), which read nothing that depends on Q.
  std::vector<geo::ExPolygons> inner_of;
  std::vector<std::vector<ExtrusionPath>> thin_of;
};

// One layer's fields with its D^i, in flight from the field stage to the streamlines.
struct Prep {
  std::shared_ptr<const LayerFields> f;
  /// D^i on f's grid (empty when the layer has no inner region); shared with the cache,
  /// which keeps it while the layer's slab of Q does not change.
  std::shared_ptr<const std::vector<float>> D = std::make_shared<const std::vector<float>>();
  /// The perimeters of the object layers i+1 .. t_layer(i), indexed: what cut_grazing cuts
  /// at and the connectors keep clear of (made once, read by both stages).
  geo::PolylineSegments perimeters;
  bool run = true;  // false: the layer keeps its cached result (incremental runs)
};

// One layer's result, as kept in the cache.
struct LayerState {
  std::shared_ptr<const Lines> lines;  // trimmed to S^i: what the layer joined
  std::shared_ptr<const Lines> carry;  // what the layer below carries: those lines and the thin parts' centrelines
  std::shared_ptr<const Lines> above;  // the carry of layer i+1 the paths were cut against (join_layer's grazing cut)
  std::shared_ptr<const std::vector<PathGroup>> groups;
  CurvyLayerReport rep;
  std::shared_ptr<const CurvyLayerDebug> debug;
};

// In flight from the streamlines to the joining.
struct Placed {
  std::shared_ptr<const Prep> prep;
  size_t i = 0;
  Lines lines;                         // trimmed to S^i (place_layer's output)
  std::shared_ptr<const Lines> shared; // the same, shared with the carry-over and the cache
  // `shared` and the centrelines of the thin parts: what the layer below carries. (Pieces the
  // grazing cut after joining takes out of this layer's paths are still carried: the layer
  // below then holds up a little more than this one prints, never less.)
  std::shared_ptr<const Lines> carry;
  std::shared_ptr<const Lines> above;  // the carry of S^{i+1} (what the grazing cut must leave resting on this layer)
  std::vector<Streamline> streamlines; // before trimming (debug)
  CurvyLayerReport rep;
  bool join = false;                   // false: keep the cached paths
  std::shared_ptr<const LayerState> cached;
};

// Everything one layer's stages read, set up once per run.
struct Setup {
  const SupportResult& support;
  const CurvyOptions& opt;
  double w = 0, d_max = 0, d_min = 0;
  /// Centreline distance at which a support bead touches a perimeter bead (and a little
  /// more): the grazing cut's and the keep-clear test's contact radius.
  double contact_r = 0;
  int gap = 0;
  FieldOptions fopt;
  StreamlineOptions sopt;
  ConnectOptions copt;
  detail::GrazingCutOptions gopt;
  size_t t_layer(size_t i) const { return i + 1 + size_t(gap); }
};

// Whether the Q-independent fields of every layer are kept in the cache (memory for time:
// an incremental run then recomputes only D^i, the streamlines and the joining).
constexpr bool kKeepFields = true;

Setup make_setup(const SupportResult& support, const CurvyOptions& opt) {
  Setup su{support, opt, 0, 0, 0, 0, 0, {}, {}, {}, {}};
  su.w = opt.print.width_mm;
  su.contact_r = (su.w + opt.perimeter_width_mm) / 2 + 0.02;
  su.d_max = opt.print.d_max_mm;
  su.d_min = curvy_d_min(opt);
  su.gap = support.top_gap_layers;
  su.fopt.transition_width_mm = opt.transition_width_mm;
  su.fopt.representation = opt.representation;
  su.sopt = curvy_streamline_options(opt);
  su.copt = curvy_connect_options(opt);
  su.copt.keep_clear_radius_mm = su.contact_r;
  su.copt.rim_clearance_mm = su.w / 2 - 0.01;
  su.gopt.contact_radius_mm = su.contact_r;
  su.gopt.min_angle_deg = opt.grazing_min_angle_deg;
  su.gopt.min_piece_mm = kMinCarriedMm;
  su.gopt.above_radius_mm = su.w;
  return su;
}

std::shared_ptr<const LayerFields> layer_fields(const Setup& su, size_t i, const std::vector<geo::Path>& fill_lines) {
  auto p = std::make_shared<LayerFields>();
  const SupportLayer& L = su.support.layers[i];
  const CurvyOptions& opt = su.opt;
  p->i = i;
  p->inner = geo::offset_ex(L.S, -su.w / 2);
  p->inner_of = detail::split_by_island(L.S, p->inner);
  {
    const auto [base, top] = support_styles(L, opt.print);
    for (size_t k = 0; k < L.S.size(); ++k)
      append_thin_support(L.S[k], p->inner_of[k], L, su.w, base, top, p->thin_of.emplace_back());
  }
  if (p->inner.empty()) return p;
  p->C_inner = geo::intersection_ex(p->inner, L.C);
  p->g = geo::RasterGrid::covering(geo::bbox(L.S), opt.cell_mm, 2 * opt.cell_mm);
  p->dom = geo::rasterize(p->g, p->inner);
  p->in_e = geo::rasterize(p->g, L.E);
  for (size_t c = 0; c < p->in_e.size(); ++c) p->in_e[c] = p->in_e[c] && p->dom[c];
  size_t ne = 0;
  for (uint8_t v : p->in_e) ne += v;
  p->e_area = double(ne) * p->g.cell * p->g.cell;  // E^i inside the line domain, on the grid
  const double turn = (su.t_layer(i) % 2) ? 90.0 : 0.0;
  const InfillDirections f = infill_directions(L.E, fill_lines, deg_to_rad(opt.infill_angle_deg + turn),
                                               deg_to_rad(opt.infill_angle_deg));
  p->B = BidirectionalField(p->g, L.S, L.E, f, su.fopt);
  p->seeds = detail::boundary_seeds(L.E, 0.5 * su.d_max);
  return p;
}

// Steps 3 of the file comment for one layer: the carried lines (`carry`, the
// lines of S^{i+1}; null when layer i+1 has no support), elongated, new lines,
// gap filling; trimmed to S^i.
void place_layer(const Setup& su, const Prep& pr, const Lines* carry, bool want_debug, Placed& out) {
  const LayerFields& p = *pr.f;
  const CurvyOptions& opt = su.opt;
  out.rep.index = p.i;
  if (p.inner.empty()) return;
  // Carry-over: the lines of S^{i+1} trimmed to C^i.
  std::vector<Streamline> carried;
  if (carry && !carry->empty() && !p.C_inner.empty()) {
    // Longest first: the Placer elongates carried lines in this order, so where two
    // ends reach for the same room, the line that carries more of the layer above
    // gets it. (The order used to be whatever Clipper's sweep gave; on the six test
    // models this order is as good or better, and it does not hang on a library's internals.)
    geo::Paths pieces = geo::intersection_polylines(to_paths(*carry), p.C_inner);
    std::vector<std::pair<double, size_t>> by_length;
    for (size_t k = 0; k < pieces.size(); ++k) by_length.push_back({-geo::length_mm(pieces[k], false), k});
    std::stable_sort(by_length.begin(), by_length.end());
    geo::Paths sorted;
    for (const auto& bl : by_length) sorted.push_back(std::move(pieces[bl.second]));
    for (auto& l : to_lines(sorted)) {
      if (l.size() < 2) continue;
      Streamline s;
      s.pts = std::move(l);
      s.seed = SeedKind::Carried;
      carried.push_back(std::move(s));
    }
  }
  SpacingField sp{&p.g, pr.D.get(), su.d_min, su.d_max};
  StreamlineStats st;
  // Under the object, short gap-filling lines are kept (unless they run along the rim):
  // where a thin band of the object overhangs the support's rim, they carry its perimeter.
  StreamlineOptions sopt = su.sopt;
  sopt.short_fill_cells = &p.in_e;
  std::vector<Streamline> sl = place_streamlines_seeded(p.B, sp, p.dom, std::move(carried), p.seeds, sopt, &st);
  Lines raw;
  for (const auto& s : sl) raw.push_back(s.pts);
  Lines trimmed;
  auto on_rim = [&](const Vec2d& q) { return geo::near_outside(p.g, p.dom, q, 2); };
  // Pieces of carried lines stay whatever their length: they
  // carry the piece above them (the stack must hold).
  for (auto& l : to_lines(geo::intersection_polylines(to_paths(raw), p.inner))) {
    const double len = polyline_length(l);
    int cx = 0, cy = 0;
    const bool carried_piece = !l.empty() && !p.C_inner.empty() && p.g.locate(l[l.size() / 2], cx, cy) &&
                               p.dom[p.g.index(cx, cy)] && !p.in_e[p.g.index(cx, cy)];
    // A short piece under the object, away from the rim of the domain (a short line
    // along the rim would run along the perimeter above, not across it).
    const bool under_object = !l.empty() && p.g.locate(l[l.size() / 2], cx, cy) && p.in_e[p.g.index(cx, cy)] &&
                              !(on_rim(l.front()) && on_rim(l.back()));
    if (len < opt.min_length_mm && !(carried_piece && len >= kMinCarriedMm) && !(under_object && len >= kMinFillMm)) {
      out.rep.dropped_short++;
      out.rep.dropped_length_mm += len;
      continue;
    }
    out.rep.line_length_mm += len;
    trimmed.push_back(std::move(l));
  }
  if (opt.grazing_min_angle_deg > 0 && !pr.perimeters.empty()) {
    out.rep.grazing_cut = detail::cut_grazing(pr.perimeters, carry, su.gopt, trimmed);
    if (out.rep.grazing_cut > 0) {
      out.rep.line_length_mm = 0;
      for (const auto& l : trimmed) out.rep.line_length_mm += polyline_length(l);
    }
  }
  // Islands where no streamline long enough fits (small column tops):
  // straight lines at d_max along d on the bed-origin grid (the baseline
  // zigzag's lines), so no island the zigzag would carry goes without
  // support; they are carried and joined like streamlines.
  for (const geo::ExPolygon& island : p.inner) {
    const geo::BBox2 bb = geo::bbox(island);
    bool any = false;
    for (const auto& l : trimmed) {
      const geo::Point a = geo::to_point(l[l.size() / 2]);
      if (a.X >= bb.min_x && a.X <= bb.max_x && a.Y >= bb.min_y && a.Y <= bb.max_y && geo::contains(island, a)) {
        any = true;
        break;
      }
    }
    if (any) continue;
    const auto zl = rectilinear_lines(geo::ExPolygons{island}, opt.print.angle_deg, su.d_max);
    if (zl.empty()) continue;
    out.rep.zigzag_islands++;
    for (const auto& z : zl) trimmed.push_back({geo::to_vec(z.a), geo::to_vec(z.b)});
  }
  out.rep.lines = trimmed.size();
  out.rep.carried = st.carried;
  out.rep.gap_fill_lines = st.gap_fill_lines;
  out.rep.dropped_short += st.dropped_short;
  out.rep.dropped_length_mm += st.dropped_length_mm;
  out.rep.healed = st.healed;
  for (int k = 0; k < kStopReasons; ++k) out.rep.stops[k] = st.stops[k];
  out.lines = std::move(trimmed);
  if (want_debug) out.streamlines = std::move(sl);
}

// Step 4 for one layer: the lines minus the interface, joined, one group per
// island in nearest-neighbour order, interface and thin parts appended.
std::shared_ptr<const LayerState> join_layer(const Setup& su, Placed& r, bool want_debug) {
  const CurvyOptions& opt = su.opt;
  const size_t i = r.i;
  const SupportLayer& L = su.support.layers[i];
  const LayerFields& p = *r.prep->f;
  const auto [base, top] = support_styles(L, opt.print);
  auto state = std::make_shared<LayerState>();
  state->lines = r.shared;
  state->carry = r.carry;
  state->above = r.above;
  if (!p.inner.empty()) detail::measure_gaps(p.g, p.in_e, p.e_area, *state->lines, su.d_max, opt.cell_mm, r.rep);  // here, off the serial stage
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
  ConnectResult cr = connect_streamlines(lines, p.inner, su.copt, cin);
  // The grazing cut again, on the joined paths: the connectors along the boundary, and
  // the lines joined to them, can still meet a perimeter side on (a connector along
  // a perimeter is refused only where it runs along it for keep_clear_contact_mm).
  // An island the cut leaves with nothing gets its paths uncut (a small column top
  // whose every line meets a perimeter side on still needs its support): they follow
  // the cut ones in `paths`, from index n_cut on.
  std::vector<std::vector<Vec2d>> uncut;
  r.rep.paths_joined = cr.paths.size();
  if (opt.grazing_min_angle_deg > 0 && !r.prep->perimeters.empty()) {
    uncut = cr.paths;
    const size_t cut = detail::cut_grazing(r.prep->perimeters, r.above.get(), su.gopt, cr.paths);
    r.rep.grazing_cut += cut;
    if (cut == 0) uncut.clear();
  }
  r.rep.paths = cr.paths.size();
  r.rep.connectors_straight = cr.straight;
  r.rep.connectors_boundary = cr.along_boundary;
  r.rep.connectors_kept_clear = cr.kept_clear;
  geo::Point pos{0, 0};
  const size_t n_cut = cr.paths.size();
  std::move(uncut.begin(), uncut.end(), std::back_inserter(cr.paths));
  std::vector<uint8_t> used(cr.paths.size(), 0);
  std::vector<geo::Path> paths;
  for (const auto& pl : cr.paths) {
    geo::Path gp;
    for (const auto& v : pl) {
      const geo::Point q = geo::to_point(v);
      if (gp.empty() || gp.back() != q) gp.push_back(q);
    }
    // The lines are traced in steps of h (0.2 mm): as printed, within 0.01 mm of them
    // with as few moves as that allows (a printer's planner stalls on runs of tiny
    // segments; PrusaSlicer's resolution is 0.0125 mm).
    paths.push_back(geo::simplify_polyline(gp, kPrintToleranceMm));
  }
  auto groups = std::make_shared<std::vector<PathGroup>>();
  for (size_t isl = 0; isl < L.S.size(); ++isl) {
    const geo::ExPolygon& island = L.S[isl];
    PathGroup g;
    g.travel_area = {island};
    const geo::BBox2 bb = geo::bbox(island);
    std::vector<size_t> mine;
    geo::ExPolygons grown;  // the island grown by 0.05 mm, for ends on its rim (made once, when needed)
    auto collect = [&](size_t from, size_t to) {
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
    };
    collect(0, n_cut);
    if (mine.empty()) {
      collect(n_cut, paths.size());
      r.rep.paths += mine.size();
    }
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
      ExtrusionPath e = base;
      e.points = paths[mine[best]];
      if (rev) std::reverse(e.points.begin(), e.points.end());
      pos = e.points.back();
      g.paths.push_back(std::move(e));
    }
    if (!dense.empty()) append_interface_lines(geo::intersection_ex(dense, p.inner_of[isl]), opt.print, top, pos, g.paths);
    g.paths.insert(g.paths.end(), p.thin_of[isl].begin(), p.thin_of[isl].end());
    if (!g.paths.empty()) groups->push_back(std::move(g));
  }
  if (want_debug && p.g.size() != 0) {
    auto d = std::make_shared<CurvyLayerDebug>();
    d->index = i;
    d->grid = p.g;
    d->D = *r.prep->D;
    d->angle.resize(p.g.size());
    for (size_t c = 0; c < p.g.size(); ++c) d->angle[c] = float(p.B.cell_angle(c));
    d->S = L.S; d->T = L.T_above; d->C = L.C; d->E = L.E;
    d->O = geo::offset_ex(L.E, -opt.transition_width_mm);
    d->lines = std::move(r.streamlines);
    d->printed_lines = lines;
    if (cin.keep_clear) d->keep_clear = cin.keep_clear->polylines;
    d->keep_clear_radius_mm = su.copt.keep_clear_radius_mm;
    d->connectors = std::move(cr.connectors);
    state->debug = std::move(d);
  }
  state->groups = std::move(groups);
  state->rep = r.rep;
  return state;
}

}  // namespace

struct CurvyCache::State {
  std::vector<float> q;              // the Q the layers were made with (zero-filled like the run's)
  std::vector<size_t> order;         // the support layers, bottom up
  size_t vertices = 0, faces = 0;
  std::vector<size_t> debug_layers;
  std::vector<std::shared_ptr<const LayerState>> layers;    // per layer index
  std::vector<std::shared_ptr<const LayerFields>> fields;   // per layer index
  std::vector<std::shared_ptr<const std::vector<float>>> density;  // D^i per layer index, for the fields' grid
};

namespace {

// The layers (by index) a change from `old_q` to `new_q` reaches directly: those
// whose slab holds a face with a changed vertex; every layer when Q was or
// becomes uniform (D ≡ Q then, with or without faces in the slab).
std::vector<uint8_t> layers_touched(const TriangleMesh& mesh, const std::vector<float>& old_q,
                                    const std::vector<float>& new_q, const QualitySlabs& slabs,
                                    const std::vector<size_t>& order, size_t n, bool old_uniform) {
  std::vector<uint8_t> out(n, 0);
  std::vector<uint8_t> vchanged(new_q.size(), 0);
  bool any = false;
  for (size_t v = 0; v < new_q.size(); ++v)
    if (old_q[v] != new_q[v]) vchanged[v] = 1, any = true;
  if (!any) return out;
  if (old_uniform || slabs.uniform()) {
    for (size_t i : order) out[i] = 1;
    return out;
  }
  std::vector<uint8_t> fmarked(mesh.faces.size(), 0);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& fc = mesh.faces[f];
    fmarked[f] = vchanged[fc[0]] || vchanged[fc[1]] || vchanged[fc[2]];
  }
  const std::vector<uint8_t> ks = slabs.slabs_with_faces(fmarked);
  for (size_t k = 0; k < order.size(); ++k) out[order[k]] = ks[k];
  return out;
}

bool is_uniform(const std::vector<float>& q) {
  return std::all_of(q.begin(), q.end(), [&](float v) { return v == q.front(); });
}

}  // namespace

CurvySupport generate_curvy_support(const std::vector<LayerToolpaths>& layers, const SupportResult& support,
                                    const TriangleMesh& mesh, const std::vector<float>& quality,
                                    const CurvyOptions& opt, const Progress& progress, CurvyCache* cache) {
  CurvySupport result;
  const size_t n = std::min(layers.size(), support.layers.size());
  result.groups.resize(n);
  std::vector<size_t> order;  // bottom up
  for (size_t i = 0; i < n; ++i)
    if (!support.layers[i].S.empty()) order.push_back(i);
  if (order.empty()) {
    if (cache) cache->clear();
    return result;
  }
  const Setup su = make_setup(support, opt);

  // Q^i: one slab per support layer (ascending z), faces bucketed once.
  std::vector<std::pair<double, double>> slabs;
  for (size_t i : order) {
    const double z_lo = support.layers[i].print_z;
    const double z_hi = su.t_layer(i) < layers.size() ? layers[su.t_layer(i)].print_z
                                                      : z_lo + (1 + su.gap) * support.layers[i].height_mm;
    slabs.push_back({z_lo, z_hi});
  }
  std::vector<float> qv = quality;
  if (qv.size() != mesh.vertices.size()) qv.assign(mesh.vertices.size(), 0.0f);
  const QualitySlabs qslabs(mesh, qv, slabs);
  std::vector<size_t> slab_of(n, 0);
  for (size_t k = 0; k < order.size(); ++k) slab_of[order[k]] = k;
  std::vector<uint8_t> want_debug(n, 0);
  for (size_t i : opt.debug_layers)
    if (i < n) want_debug[i] = 1;

  // What an earlier run left, and which layers a change of Q reaches directly.
  const CurvyCache::State* old = cache && cache->state ? cache->state.get() : nullptr;
  if (old && (old->order != order || old->vertices != mesh.vertices.size() || old->faces != mesh.faces.size() ||
              old->q.size() != qv.size() || old->layers.size() != n))
    old = nullptr;  // not the same inputs: from scratch
  std::vector<uint8_t> touched(n, 0);
  if (old) {
    touched = layers_touched(mesh, old->q, qv, qslabs, order, n, is_uniform(old->q));
    // A layer newly asked for in pictures runs again to keep its fields and lines (the
    // carry-over from the cached layer above makes it the same as in a full run).
    for (size_t i : order)
      if (want_debug[i] && (!old->layers[i] || !old->layers[i]->debug)) touched[i] = 1;
  } else {
    for (size_t i : order) touched[i] = 1;
  }
  size_t top = order.size(), lowest = order.size();  // positions in `order` of the topmost and lowest touched layer
  for (size_t k = order.size(); k-- > 0;)
    if (touched[order[k]]) {
      if (top == order.size()) top = k;
      lowest = k;
    }
  auto state = std::make_shared<CurvyCache::State>();
  state->q = qv;
  state->order = order;
  state->vertices = mesh.vertices.size();
  state->faces = mesh.faces.size();
  state->debug_layers = opt.debug_layers;
  state->layers.resize(n);
  state->fields.resize(n);
  state->density.resize(n);
  if (old) {
    state->layers = old->layers;
    state->fields = old->fields;
    state->density = old->density;
    for (size_t i : order)  // pictures no longer asked for are not kept
      if (state->layers[i] && state->layers[i]->debug && !want_debug[i]) {
        auto st = std::make_shared<LayerState>(*state->layers[i]);
        st->debug.reset();
        state->layers[i] = std::move(st);
      }
  }

  std::atomic<int64_t> t_fields{0}, t_lines{0}, t_connect{0};
  std::atomic<size_t> placed{0}, joined{0};
  if (top < order.size()) {
    // Serial state of the carry-over: the lines each layer leaves for the one below, as of this run.
    std::vector<std::shared_ptr<const Lines>> lines_now(n);
    for (size_t i : order)
      if (state->layers[i]) lines_now[i] = state->layers[i]->carry ? state->layers[i]->carry : state->layers[i]->lines;
    std::vector<std::shared_ptr<const LayerState>> made(n);     // written once per layer, by one stage
    std::vector<std::shared_ptr<const LayerFields>> fields(n);  // written by the streamline stage
    std::vector<std::shared_ptr<const std::vector<float>>> density(n);  // written by the preparing stage
    bool carry_changed = false;  // the lines of the layer above came out different from the cache's
    std::atomic<bool> stopping{false};  // nothing further down changes
    size_t next = top + 1;       // input: top down
    size_t done = 0;
    const size_t to_run = top + 1 - (old ? lowest : 0);
    const auto caller = std::this_thread::get_id();
    const size_t tokens = 2 * std::max<size_t>(1, std::thread::hardware_concurrency()) + 2;
    tbb::parallel_pipeline(
        tokens,
        tbb::make_filter<void, size_t>(tbb::filter_mode::serial_in_order,
                                       [&](tbb::flow_control& fc) -> size_t {
                                         if (next == 0 || stopping.load()) { fc.stop(); return 0; }
                                         return order[--next];
                                       }) &
            tbb::make_filter<size_t, std::shared_ptr<const Prep>>(
                tbb::filter_mode::parallel,
                [&](size_t i) {
                  auto pr = std::make_shared<Prep>();
                  if (stopping.load()) {
                    pr->run = false;
                    return std::shared_ptr<const Prep>(pr);
                  }
                  progress.check();
                  Timer tm(t_fields);
                  pr->f = state->fields[i];
                  if (!pr->f) {
                    const size_t t = su.t_layer(i);
                    // f: the object's own lines on the layer this one carries.
                    pr->f = layer_fields(su, i, t < layers.size() ? object_fill_lines(layers[t]) : std::vector<geo::Path>{});
                  }
                  if (!pr->f->inner.empty()) {
                    // D^i reads only the layer's slab of Q: unchanged unless the layer is
                    // touched, and the fields' grid is the cached one whenever D is.
                    const auto& kept = state->density[i];
                    if (old && !touched[i] && state->fields[i] && kept && kept->size() == pr->f->g.size())
                      pr->D = kept;
                    else
                      pr->D = std::make_shared<const std::vector<float>>(qslabs.density(slab_of[i], pr->f->g));
                    if (cache && kKeepFields) density[i] = pr->D;
                  }
                  // `layers` holds the object's paths only while the pattern is made (the
                  // support is inserted afterwards).
                  if (!pr->f->inner.empty() && (opt.grazing_min_angle_deg > 0 || opt.connectors_clear_perimeters)) {
                    std::vector<std::vector<Vec2d>> perims;
                    for (size_t t = i + 1; t <= su.t_layer(i) && t < layers.size(); ++t) {
                      auto v = object_perimeters(layers[t]);
                      std::move(v.begin(), v.end(), std::back_inserter(perims));
                    }
                    pr->perimeters = geo::PolylineSegments(std::move(perims));
                  }
                  return std::shared_ptr<const Prep>(pr);
                }) &
            tbb::make_filter<std::shared_ptr<const Prep>, std::shared_ptr<Placed>>(
                tbb::filter_mode::serial_in_order,
                [&](std::shared_ptr<const Prep> p) -> std::shared_ptr<Placed> {
                  if (!p->run || stopping.load()) return nullptr;
                  progress.check();
                  Timer tm(t_lines);
                  const size_t i = p->f->i;
                  const std::shared_ptr<const LayerState> cached = state->layers[i];
                  const bool above = i + 1 < n && !support.layers[i + 1].S.empty();
                  if (cached && !touched[i] && !(carry_changed && above)) {
                    // Nothing this layer reads changed: it keeps its result, and so does
                    // everything below unless a lower layer's D changed.
                    carry_changed = false;
                    if (i < order[lowest]) stopping.store(true);
                    return nullptr;
                  }
                  auto out = std::make_shared<Placed>();
                  out->i = i;
                  out->prep = p;
                  out->cached = cached;
                  if (above) out->above = lines_now[i + 1];
                  place_layer(su, *p, out->above.get(), want_debug[i] != 0, *out);
                  ++placed;
                  if (cache && kKeepFields) fields[i] = p->f;  // else freed once the layer is joined
                  out->shared = std::make_shared<const Lines>(std::move(out->lines));
                  // The thin parts' one-line paths (append_thin_support) are carried down
                  // too: the support below must hold them up as it holds the lines.
                  out->carry = out->shared;
                  if (std::any_of(p->f->thin_of.begin(), p->f->thin_of.end(), [](const auto& t) { return !t.empty(); })) {
                    Lines down = *out->shared;
                    for (const auto& isl : p->f->thin_of)
                      for (const ExtrusionPath& e : isl) {
                        std::vector<Vec2d> v;
                        for (const geo::Point& q : e.points) v.push_back(geo::to_vec(q));
                        if (v.size() >= 2) down.push_back(std::move(v));
                      }
                    out->carry = std::make_shared<const Lines>(std::move(down));
                  }
                  carry_changed = !cached || !cached->lines || *cached->lines != *out->shared;
                  // The same lines make the same paths only if the layer above's carry, which
                  // the grazing cut after joining leaves alone, is the one they were cut against
                  // (lines_now holds a new pointer whenever a layer's carry changes).
                  out->join = carry_changed || want_debug[i] || (cached && cached->above != out->above);
                  if (carry_changed) {
                    lines_now[i] = out->carry;
                  } else if (!out->join) {
                    // The same lines make the same paths: keep them, with this run's figures of the lines.
                    auto st = std::make_shared<LayerState>(*cached);
                    const CurvyLayerReport was = st->rep;
                    st->rep = out->rep;
                    st->rep.paths = was.paths;
                    st->rep.connectors_straight = was.connectors_straight;
                    st->rep.connectors_boundary = was.connectors_boundary;
                    st->rep.connectors_kept_clear = was.connectors_kept_clear;
                    st->rep.paths_joined = was.paths_joined;
                    st->rep.grazing_cut = was.grazing_cut;
                    st->rep.e_area_mm2 = was.e_area_mm2;
                    st->rep.uncovered_mm2 = was.uncovered_mm2;
                    st->rep.max_gap_mm = was.max_gap_mm;
                    made[i] = std::move(st);
                  }
                  ++done;
                  if (std::this_thread::get_id() == caller)
                    progress("support", 0.2 + 0.7 * double(done) / double(std::max<size_t>(1, to_run)));
                  return out;
                }) &
            tbb::make_filter<std::shared_ptr<Placed>, void>(
                tbb::filter_mode::parallel, [&](std::shared_ptr<Placed> r) {
                  if (!r || !r->join) return;
                  progress.check();
                  Timer tm(t_connect);
                  made[r->i] = join_layer(su, *r, want_debug[r->i] != 0);
                  ++joined;
                }));
    // The run completed: its layers replace the cached ones.
    for (size_t i : order) {
      if (made[i]) state->layers[i] = made[i];
      if (fields[i]) state->fields[i] = kKeepFields ? fields[i] : nullptr;
      if (density[i]) state->density[i] = density[i];
    }
  }
  for (size_t i : order) {
    const auto& ls = state->layers[i];
    CURVY_ASSERT(ls && ls->groups, "every support layer has a result after a completed run (made or cached)");
    result.groups[i] = ls->groups;
    result.report.layers.push_back(ls->rep);
    if (ls->debug && want_debug[i]) result.debug.push_back(*ls->debug);
  }
  result.layers_placed = placed.load();
  result.layers_joined = joined.load();
  result.report.fields_s = double(t_fields.load()) * 1e-9;
  result.report.streamlines_s = double(t_lines.load()) * 1e-9;
  result.report.connect_s = double(t_connect.load()) * 1e-9;
  if (cache) cache->state = std::move(state);
  progress("support", 1.0);
  return result;
}

CurvyReport add_curvy_support(std::vector<LayerToolpaths>& layers, const SupportResult& support,
                              const TriangleMesh& mesh, const std::vector<float>& quality, const CurvyOptions& opt,
                              const Progress& progress, std::vector<CurvyLayerDebug>* debug) {
  CurvySupport s = generate_curvy_support(layers, support, mesh, quality, opt, progress);
  for (size_t i = 0; i < s.groups.size(); ++i)
    if (s.groups[i]) insert_support_groups(layers[i], *s.groups[i]);
  if (debug)
    for (auto& d : s.debug) debug->push_back(std::move(d));
  return s.report;
}

}  // namespace curvy

#include "curvy/toolpath/curvy_zigzag.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "curvy/path/path_helpers.hpp"
#include "curvy/toolpath/density.hpp"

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

using Clock = std::chrono::steady_clock;

// Carried pieces shorter than this are dropped after all (below a line width
// they are dots, not lines).
constexpr double kMinCarriedMm = 0.4;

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


// Points along the rings of E at `pitch` (the paper's first seed is "an
// arbitrary point on the boundary of E^i"; we offer the whole boundary, in order).
std::vector<Vec2d> boundary_seeds(const geo::ExPolygons& E, double pitch) {
  std::vector<Vec2d> out;
  auto ring = [&](const geo::Path& r) {
    double carry = 0;
    for (size_t k = 0; k < r.size(); ++k) {
      const Vec2d a = geo::to_vec(r[k]), b = geo::to_vec(r[(k + 1) % r.size()]);
      const double len = norm(b - a);
      double s = carry;
      for (; s < len; s += pitch) out.push_back(a + (b - a) * (s / len));
      carry = s - len;
    }
  };
  for (const auto& e : E) {
    ring(e.contour);
    for (const auto& h : e.holes) ring(h);
  }
  return out;
}

struct Prep {
  size_t i = 0;
  geo::ExPolygons inner;      // S^i shrunk by w/2: where line centres go
  geo::ExPolygons C_inner;    // C^i ∩ inner: where lines from above are carried
  detail::Grid2 g;
  std::vector<uint8_t> dom, in_e;
  std::vector<float> D;
  BidirectionalField B;
  std::vector<Vec2d> seeds;
  double e_area = 0;
};

struct Placed {
  std::unique_ptr<Prep> prep;
  Lines lines;                         // trimmed to S^i
  std::vector<Streamline> streamlines; // before trimming (debug)
  CurvyLayerReport rep;
};

}  // namespace

CurvyReport add_curvy_support(std::vector<LayerToolpaths>& layers, const SupportResult& support,
                              const TriangleMesh& mesh, const std::vector<float>& quality, const CurvyOptions& opt,
                              const Progress& progress, std::vector<CurvyLayerDebug>* debug) {
  CurvyReport report;
  const size_t n = std::min(layers.size(), support.layers.size());
  std::vector<size_t> order;  // bottom up
  for (size_t i = 0; i < n; ++i)
    if (!support.layers[i].S.empty()) order.push_back(i);
  if (order.empty()) return report;
  const double w = opt.print.width_mm;
  const double d_max = opt.print.d_max_mm, d_min = std::clamp(opt.d_min_ratio, 0.01, 1.0) * d_max;
  const int gap = support.top_gap_layers;
  auto t_layer = [&](size_t i) { return i + 1 + size_t(gap); };

  // Q^i: one slab per support layer (ascending z), faces bucketed once.
  std::vector<std::pair<double, double>> slabs;
  for (size_t i : order) {
    const double z_lo = support.layers[i].print_z;
    const double z_hi = t_layer(i) < layers.size() ? layers[t_layer(i)].print_z
                                                   : z_lo + (1 + gap) * support.layers[i].height_mm;
    slabs.push_back({z_lo, z_hi});
  }
  std::vector<float> qv = quality;
  if (qv.size() != mesh.vertices.size()) qv.assign(mesh.vertices.size(), 0.0f);
  const QualitySlabs qslabs(mesh, qv, slabs);
  std::vector<size_t> slab_of(n, 0);
  for (size_t k = 0; k < order.size(); ++k) slab_of[order[k]] = k;
  // f: the object's own lines on the layer each support layer carries (read before any support is added).
  std::vector<std::vector<geo::Path>> fill_lines(n);
  tbb::parallel_for(size_t(0), order.size(), [&](size_t k) {
    const size_t t = t_layer(order[k]);
    if (t < layers.size()) fill_lines[order[k]] = object_fill_lines(layers[t]);
  });
  // The perimeters the connectors keep clear of: those of every object layer the support
  // layer carries (i+1 up to the contact layer t_layer(i)).
  std::vector<std::vector<std::vector<Vec2d>>> perims(n);
  if (opt.connectors_clear_perimeters)
    tbb::parallel_for(size_t(0), order.size(), [&](size_t k) {
      const size_t i = order[k];
      for (size_t t = i + 1; t <= t_layer(i) && t < layers.size(); ++t) {
        auto v = object_perimeters(layers[t]);
        std::move(v.begin(), v.end(), std::back_inserter(perims[i]));
      }
    });

  std::atomic<int64_t> t_fields{0}, t_lines{0}, t_connect{0};
  FieldOptions fopt;
  fopt.transition_width_mm = opt.transition_width_mm;
  fopt.representation = opt.representation;
  StreamlineOptions sopt;
  sopt.d_max_mm = d_max;
  sopt.d_min_mm = d_min;
  sopt.d_test_ratio = opt.d_test_ratio;
  sopt.step_mm = std::min(opt.step_mm, 0.25 * d_min);
  sopt.min_length_mm = opt.min_length_mm;
  sopt.gap_fill = opt.gap_fill;
  ConnectOptions copt;
  copt.method = opt.join;
  copt.straight_max_mm = 1.5 * d_max;
  copt.boundary_max_mm = 3.0 * d_max;

  std::vector<std::vector<PathGroup>> out_groups(n);
  std::vector<CurvyLayerReport> reps(n);
  std::vector<uint8_t> want_debug(n, 0);
  for (size_t i : opt.debug_layers)
    if (i < n) want_debug[i] = 1;
  std::vector<CurvyLayerDebug> dbg(n);

  // Serial state of the carry-over.
  Lines carry;
  size_t carry_index = SIZE_MAX;
  size_t next = order.size();  // input: top down
  size_t done = 0;
  const auto caller = std::this_thread::get_id();
  const size_t tokens = 2 * std::max<size_t>(1, std::thread::hardware_concurrency()) + 2;

  tbb::parallel_pipeline(
      tokens,
      tbb::make_filter<void, size_t>(tbb::filter_mode::serial_in_order,
                                     [&](tbb::flow_control& fc) -> size_t {
                                       if (next == 0) { fc.stop(); return 0; }
                                       return order[--next];
                                     }) &
          tbb::make_filter<size_t, std::shared_ptr<Prep>>(
              tbb::filter_mode::parallel,
              [&](size_t i) {
                progress.check();
                Timer tm(t_fields);
                auto p = std::make_shared<Prep>();
                const SupportLayer& L = support.layers[i];
                p->i = i;
                p->inner = geo::offset_ex(L.S, -w / 2);
                if (p->inner.empty()) return p;
                p->C_inner = geo::intersection_ex(p->inner, L.C);
                p->g = detail::Grid2::covering(geo::bbox(L.S), opt.cell_mm, 2 * opt.cell_mm);
                p->dom = detail::rasterize(p->g, p->inner);
                p->in_e = detail::rasterize(p->g, L.E);
                for (size_t c = 0; c < p->in_e.size(); ++c) p->in_e[c] = p->in_e[c] && p->dom[c];
                {
                  size_t ne = 0;
                  for (uint8_t v : p->in_e) ne += v;
                  p->e_area = double(ne) * p->g.cell * p->g.cell;  // E^i inside the line domain, on the grid
                }
                p->D = qslabs.density(slab_of[i], p->g);
                const double turn = (t_layer(i) % 2) ? 90.0 : 0.0;
                const InfillDirections f = infill_directions(L.E, fill_lines[i], deg_to_rad(opt.infill_angle_deg + turn),
                                                             deg_to_rad(opt.infill_angle_deg));
                p->B = BidirectionalField(p->g, L.S, L.E, f, fopt);
                p->seeds = boundary_seeds(L.E, 0.5 * d_max);
                return p;
              }) &
          tbb::make_filter<std::shared_ptr<Prep>, std::shared_ptr<Placed>>(
              tbb::filter_mode::serial_in_order,
              [&](std::shared_ptr<Prep> p) {
                progress.check();
                Timer tm(t_lines);
                auto out = std::make_shared<Placed>();
                const size_t i = p->i;
                out->rep.index = i;
                if (p->inner.empty()) {
                  carry.clear();
                  carry_index = i;
                  out->prep.reset(new Prep(std::move(*p)));
                  return out;
                }
                // Carry-over: the lines of S^{i+1} trimmed to C^i.
                std::vector<Streamline> carried;
                if (carry_index == i + 1 && !carry.empty() && !p->C_inner.empty()) {
                  for (auto& l : to_lines(geo::intersection_polylines(to_paths(carry), p->C_inner))) {
                    if (l.size() < 2) continue;
                    Streamline s;
                    s.pts = std::move(l);
                    s.seed = SeedKind::Carried;
                    carried.push_back(std::move(s));
                  }
                }
                SpacingField sp{&p->g, &p->D, d_min, d_max};
                StreamlineStats st;
                std::vector<Streamline> sl = place_streamlines_seeded(p->B, sp, p->dom, std::move(carried), p->seeds, sopt, &st);
                Lines raw;
                for (const auto& s : sl) raw.push_back(s.pts);
                Lines trimmed;
                // Pieces of carried lines stay whatever their length: they
                // carry the piece above them (the stack must hold).
                for (auto& l : to_lines(geo::intersection_polylines(to_paths(raw), p->inner))) {
                  const double len = polyline_length(l);
                  int cx = 0, cy = 0;
                  const bool carried_piece = !l.empty() && !p->C_inner.empty() && p->g.locate(l[l.size() / 2], cx, cy) &&
                                             p->dom[p->g.index(cx, cy)] && !p->in_e[p->g.index(cx, cy)];
                  if (len < opt.min_length_mm && !(carried_piece && len >= kMinCarriedMm)) {
                    out->rep.dropped_short++;
                    out->rep.dropped_length_mm += len;
                    continue;
                  }
                  out->rep.line_length_mm += len;
                  trimmed.push_back(std::move(l));
                }
                // Islands where no streamline long enough fits (small column
                // tops): straight lines at d_max along d on the bed-origin grid
                // (the baseline zigzag's lines), so no island the zigzag would
                // carry goes without support; they are carried and joined like
                // streamlines.
                for (const geo::ExPolygon& island : p->inner) {
                  const geo::BBox2 bb = geo::bbox(island);
                  bool any = false;
                  for (const auto& l : trimmed) {
                    const geo::Point a = geo::to_point(l[l.size() / 2]);
                    if (a.X >= bb.min_x && a.X <= bb.max_x && a.Y >= bb.min_y && a.Y <= bb.max_y &&
                        geo::contains(island, a)) { any = true; break; }
                  }
                  if (any) continue;
                  const auto zl = rectilinear_lines(geo::ExPolygons{island}, opt.print.angle_deg, d_max);
                  if (zl.empty()) continue;
                  out->rep.zigzag_islands++;
                  for (const auto& z : zl) trimmed.push_back({geo::to_vec(z.a), geo::to_vec(z.b)});
                }
                out->rep.lines = trimmed.size();
                out->rep.carried = st.carried;
                out->rep.gap_fill_lines = st.gap_fill_lines;
                out->rep.dropped_short += st.dropped_short;
                out->rep.dropped_length_mm += st.dropped_length_mm;
                out->rep.healed = st.healed;
                for (int k = 0; k < kStopReasons; ++k) out->rep.stops[k] = st.stops[k];
                // Gaps under the object, measured on the lines as printed.
                {
                  std::vector<Streamline> as_printed(trimmed.size());
                  for (size_t k = 0; k < trimmed.size(); ++k) as_printed[k].pts = trimmed[k];
                  const auto dist = distance_to_lines(p->g, as_printed, d_max + 2 * opt.cell_mm);
                  const double cell2 = p->g.cell * p->g.cell;
                  out->rep.e_area_mm2 = p->e_area;
                  for (size_t c = 0; c < dist.size(); ++c) {
                    if (!p->in_e[c]) continue;
                    const double d = std::min(double(dist[c]), d_max + 2 * opt.cell_mm);
                    out->rep.max_gap_mm = std::max(out->rep.max_gap_mm, 2 * d);
                    if (d > 0.5 * d_max) out->rep.uncovered_mm2 += cell2;
                  }
                }
                carry = trimmed;
                carry_index = i;
                out->lines = std::move(trimmed);
                if (want_debug[i]) out->streamlines = std::move(sl);
                out->prep.reset(new Prep(std::move(*p)));
                ++done;
                if (std::this_thread::get_id() == caller) progress("support", 0.2 + 0.7 * double(done) / double(order.size()));
                return out;
              }) &
          tbb::make_filter<std::shared_ptr<Placed>, void>(
              tbb::filter_mode::parallel, [&](std::shared_ptr<Placed> r) {
                progress.check();
                Timer tm(t_connect);
                const size_t i = r->rep.index;
                const SupportLayer& L = support.layers[i];
                const Prep& p = *r->prep;
                const auto [base, top] = support_styles(L, opt.print);
                Lines lines = std::move(r->lines);
                geo::ExPolygons dense;
                if (!L.interface.empty() && !p.inner.empty()) {
                  dense = geo::intersection_ex(p.inner, L.interface);
                  if (!dense.empty()) lines = to_lines(geo::difference_polylines(to_paths(lines), dense));
                }
                ConnectOptions lopt = copt;
                lopt.keep_clear = std::move(perims[i]);
                lopt.keep_clear_radius_mm = (w + opt.perimeter_width_mm) / 2 + 0.02;
                ConnectResult cr = connect_streamlines(lines, p.inner, lopt);
                if (want_debug[i]) {
                  dbg[i].printed_lines = lines;
                  dbg[i].keep_clear = lopt.keep_clear;
                  dbg[i].keep_clear_radius_mm = lopt.keep_clear_radius_mm;
                }
                r->rep.paths = cr.paths.size();
                r->rep.connectors_straight = cr.straight;
                r->rep.connectors_boundary = cr.along_boundary;
                r->rep.connectors_kept_clear = cr.kept_clear;
                // One group per island; paths in nearest-neighbour order.
                geo::Point pos{0, 0};
                std::vector<uint8_t> used(cr.paths.size(), 0);
                std::vector<geo::Path> paths;
                for (const auto& pl : cr.paths) {
                  geo::Path gp;
                  for (const auto& v : pl) {
                    const geo::Point q = geo::to_point(v);
                    if (gp.empty() || gp.back() != q) gp.push_back(q);
                  }
                  paths.push_back(std::move(gp));
                }
                for (const geo::ExPolygon& island : L.S) {
                  PathGroup g;
                  g.travel_area = {island};
                  const geo::BBox2 bb = geo::bbox(island);
                  std::vector<size_t> mine;
                  geo::ExPolygons grown;  // the island grown by 0.05 mm, for ends on its rim (made once, when needed)
                  for (size_t k = 0; k < paths.size(); ++k) {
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
                  const geo::ExPolygons island_inner = geo::offset_ex(geo::ExPolygons{island}, -w / 2);
                  if (!dense.empty()) append_interface_lines(geo::intersection_ex(dense, island_inner), opt.print, top, pos, g.paths);
                  append_thin_support(island, island_inner, L, w, base, top, g.paths);
                  if (!g.paths.empty()) out_groups[i].push_back(std::move(g));
                }
                if (want_debug[i]) {
                  CurvyLayerDebug& d = dbg[i];
                  d.index = i;
                  d.grid = p.g;
                  d.D = p.D;
                  d.angle.resize(p.g.size());
                  for (size_t c = 0; c < p.g.size(); ++c) d.angle[c] = float(p.B.cell_angle(c));
                  d.S = L.S; d.T = L.T_above; d.C = L.C; d.E = L.E;
                  d.O = geo::offset_ex(L.E, -opt.transition_width_mm);
                  d.lines = std::move(r->streamlines);
                  d.connectors = std::move(cr.connectors);
                }
                reps[i] = r->rep;
              }));

  for (size_t i : order) {
    insert_support_groups(layers[i], std::move(out_groups[i]));
    report.layers.push_back(reps[i]);
  }
  if (debug)
    for (size_t i = 0; i < n; ++i)
      if (want_debug[i] && dbg[i].grid.size() != 0) debug->push_back(std::move(dbg[i]));
  report.fields_s = double(t_fields.load()) * 1e-9;
  report.streamlines_s = double(t_lines.load()) * 1e-9;
  report.connect_s = double(t_connect.load()) * 1e-9;
  progress("support", 1.0);
  return report;
}

}  // namespace curvy

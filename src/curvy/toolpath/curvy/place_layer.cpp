// Phase 2 of the curvy pattern (layer_state.hpp): one layer's streamlines (Sec. 3.4.2),
// carried from the layer above, elongated, new ones, gap filling; trimmed to S^i.
#include <algorithm>
#include <iterator>

#include "curvy/path/path_helpers.hpp"
#include "curvy/toolpath/curvy/layer_state.hpp"
#include "curvy/toolpath/curvy/stripes.hpp"

namespace curvy::curvy_phase {

namespace {

// Carry-over: the lines of S^{i+1} trimmed to C^i, longest first. The Placer elongates
// carried lines in this order, so where two ends reach for the same room, the line that
// carries more of the layer above gets it (and the result does not hang on the order
// Clipper's sweep happens to give).
std::vector<Streamline> carried_lines(const LayerFields& p, const Lines* carry) {
  std::vector<Streamline> carried;
  if (!carry || carry->empty() || p.C_inner.empty()) return carried;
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
  return carried;
}

// The placed lines trimmed to S^i's line domain; short pieces are dropped unless they
// carry the layer above (pieces of carried lines stay whatever their length: the stack
// must hold) or lie under the object away from the rim.
Lines trimmed_lines(const Setup& su, const LayerFields& p, const std::vector<Streamline>& sl, CurvyLayerReport& rep) {
  Lines raw;
  for (const auto& s : sl) raw.push_back(s.pts);
  Lines trimmed;
  auto on_rim = [&](const Vec2d& q) { return geo::near_outside(p.g, p.dom, q, 2); };
  for (auto& l : to_lines(geo::intersection_polylines(to_paths(raw), p.inner))) {
    const double len = polyline_length(l);
    int cx = 0, cy = 0;
    const bool carried_piece = !l.empty() && !p.C_inner.empty() && p.g.locate(l[l.size() / 2], cx, cy) &&
                               p.dom[p.g.index(cx, cy)] && !p.in_e[p.g.index(cx, cy)];
    // A short piece under the object, away from the rim of the domain (a short line
    // along the rim would run along the perimeter above, not across it).
    const bool under_object = !l.empty() && p.g.locate(l[l.size() / 2], cx, cy) && p.in_e[p.g.index(cx, cy)] &&
                              !(on_rim(l.front()) && on_rim(l.back()));
    if (len < su.opt.min_length_mm && !(carried_piece && len >= kMinCarriedMm) &&
        !(under_object && len >= kMinFillMm)) {
      rep.dropped_short++;
      rep.dropped_length_mm += len;
      continue;
    }
    rep.line_length_mm += len;
    trimmed.push_back(std::move(l));
  }
  return trimmed;
}

// Islands where no streamline long enough fits (small column tops): straight lines at
// d_max along d on the bed-origin grid (the baseline zigzag's lines), so no island the
// zigzag would carry goes without support; they are carried and joined like streamlines.
void fill_bare_islands(const Setup& su, const LayerFields& p, Lines& trimmed, CurvyLayerReport& rep) {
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
    const auto zl = rectilinear_lines(geo::ExPolygons{island}, su.opt.print.angle_deg, su.d_max);
    if (zl.empty()) continue;
    rep.zigzag_islands++;
    for (const auto& z : zl) trimmed.push_back({geo::to_vec(z.a), geo::to_vec(z.b)});
  }
}

// The stripes placement's lines: the level set of the layer's phase field, carried into
// the streamline placer with the lines the layer above placed as streamlines (in C^i);
// the placer keeps the level sets as they are, elongates the carried lines along B^i and
// seeds new lines where they leave gaps (where
// psi is near zero: the field turns faster than lines d_sep apart can follow, as at a
// perimeter parallel to the lines inside). Those new lines are carried down as lines.
constexpr uint8_t kLevelSetTag = 1;

// Lines the placer must keep as they are (tag them, fixed_tag_options) and only fill gaps between.
void add_fixed(StreamlineInput& in, Lines lines, uint8_t tag) {
  for (auto& l : lines) {
    Streamline s;
    s.pts = std::move(l);
    s.tag = tag;
    in.carried.push_back(std::move(s));
  }
}

// The shortest gap-filling line of the stripes placement, in d_max (stripe_lines).
// Measured at Q = 0 on the shared models against 1, 1.5 and no filling at all
// (docs/benchmarks.md): 2.5 drops the stubs, keeps the long fills that join.
constexpr double kMinFillDmax = 2.5;

// The placer as a gap filler around lines it keeps (those tagged `tag`): no seeds beside
// carried lines, no grid seeds, no healing.
StreamlineOptions fixed_tag_options(const StreamlineOptions& base, uint8_t tag) {
  StreamlineOptions so = base;
  so.seed_beside_carried = false;
  so.grid_seeds = false;
  so.heal_tracks = false;
  so.fixed_tag = tag;
  return so;
}

// The lines, and in `ph` the phase field the layer below carries (its extras filled).
std::vector<Streamline> stripe_lines(const Setup& su, const Prep& pr, const PhaseField* above_phase,
                                     std::shared_ptr<PhaseField>& ph, StreamlineStats& st) {
  const LayerFields& p = *pr.f;
  ph = solve_phase(su, pr, above_phase, pr.stack.get());
  StreamlineInput in;
  add_fixed(in, phase_lines(*ph), kLevelSetTag);
  auto carried = carried_lines(p, above_phase ? &above_phase->extras : nullptr);
  std::move(carried.begin(), carried.end(), std::back_inserter(in.carried));
  in.short_fill_cells = &p.in_e;
  SpacingField sp{&p.g, pr.D.get(), su.d_min, su.d_max};
  StreamlineOptions so = fixed_tag_options(su.sopt, kLevelSetTag);
  so.fill_test_ratio = so.d_test_ratio;
  // Gaps are filled only where wider than 1.2·d_sep (and 1.2·d_max): the level sets are
  // spaced a little under d_sep (kStripeDensity), and filling every gap a hair over d_sep
  // put a line between most pairs of them (measured: +40-70% material on the shared
  // models at Q = 0, against +2-30% at 1.2). And only under the object (E^i), where a gap
  // leaves a perimeter or infill line unsupported: elsewhere a filling line is a piece with
  // two ends of its own (measured at Q = 0 on the shared models: paths per layer a median
  // 1.78x the zigzag's with the fill everywhere, 1.70x under the object only). With no fill
  // at all, 31% of the anchor's contact perimeter was farther than d_max/2 from a line,
  // where the field turns a right angle at the rim of its plate.
  so.fill_gap_ratio = so.fill_gap_max_ratio = 1.2;
  so.fill_everywhere = false;
  // And only lines of kMinFillDmax·d_max or longer. A shorter filling line is a piece with
  // two ends inside S^i that no connector can join, carried down the whole column: a fin
  // with a travel of its own on every layer (the gazebo: five such pieces under its roof,
  // 13 paths per layer against the zigzag's 2). The gap it filled is closed by the gap
  // teeth instead, which grow from a neighbour up to 1.5·d_max out (gap_teeth.hpp).
  so.min_length_mm = so.min_fill_length_mm = std::max(so.min_length_mm, kMinFillDmax * su.d_max);
  std::vector<Streamline> sl = place_streamlines_seeded(p.B, sp, p.dom, std::move(in), so, &st);
  // What the layer below carries as lines: the new lines (the level sets it makes again
  // from the phase it carries; they are not elongated, so nothing of them is lost).
  Lines extras;
  for (const auto& s : sl)
    if (s.tag != kLevelSetTag) extras.push_back(s.pts);
  // Pieces shorter than a carried piece may be are not carried (the trim to S^i cuts a line
  // that weaves along the rim into crumbs, and each crumb, elongated, was cut again: on the
  // armadillo their number doubled layer by layer). And however the lines come out, the
  // carried ones can never be longer than lines d_min apart filling S^i twice over.
  double budget = 2 * geo::area_mm2(p.inner) / std::max(su.d_min, 1e-3), carried_mm = 0;
  for (auto& l : to_lines(geo::intersection_polylines(to_paths(extras), p.inner))) {
    const double len = polyline_length(l);
    if (len < kMinCarriedMm || carried_mm + len > budget) continue;
    carried_mm += len;
    ph->extras.push_back(std::move(l));
  }
  // The one-line paths of the parts too thin for a line are carried too (as CurvyRun's
  // carry_of carries them with the streamlines).
  Lines thin = thin_centrelines(p);
  std::move(thin.begin(), thin.end(), std::back_inserter(ph->extras));
  return sl;
}

// d_max as a hard limit under the object. Eq. 3's spacing is what the lines aim at, but
// lines that fan apart, stop d_test short of a neighbour or lose a piece to the grazing
// cut leave wider gaps (measured at Q = 0 on the shared models: 2-19% of E^i farther than
// d_max/2 from every line). A second pass of the placer's gap filling, with the layer's
// final lines held as they are, seeds lines where E^i (and only there) is farther than
// d_max/2 from them. Returns the new lines, trimmed as the others.
constexpr uint8_t kFinalTag = 2;
Lines cover_gaps(const Setup& su, const Prep& pr, const Lines& lines, CurvyLayerReport& rep) {
  const LayerFields& p = *pr.f;
  if (std::find(p.in_free.begin(), p.in_free.end(), uint8_t(1)) == p.in_free.end()) return {};
  StreamlineInput in;
  add_fixed(in, lines, kFinalTag);
  in.short_fill_cells = &p.in_free;
  SpacingField sp{&p.g, pr.D.get(), su.d_min, su.d_max};
  StreamlineOptions so = fixed_tag_options(su.sopt, kFinalTag);
  so.fill_everywhere = false;
  // Against d_max alone, whatever d_sep is: min(1e9·d_sep, 1·d_max).
  so.fill_gap_ratio = 1e9;
  so.fill_gap_max_ratio = 1.0;
  StreamlineStats st;
  std::vector<Streamline> sl = place_streamlines_seeded(p.B, sp, p.dom, std::move(in), so, &st);
  std::erase_if(sl, [](const Streamline& s) { return s.tag == kFinalTag; });
  rep.gap_fill_lines += sl.size();
  return trimmed_lines(su, p, sl, rep);
}

}  // namespace

void place_layer(const Setup& su, const Prep& pr, const Lines* carry, const PhaseField* above_phase, bool want_debug,
                 Placed& out) {
  const LayerFields& p = *pr.f;
  out.rep.index = p.i;
  if (p.inner.empty()) return;
  StreamlineStats st;
  std::vector<Streamline> sl;
  std::shared_ptr<PhaseField> phase;  // stripes: what the layer below carries
  if (su.opt.placement == CurvyPlacement::Stripes) {
    sl = stripe_lines(su, pr, above_phase, phase, st);
  } else {
    SpacingField sp{&p.g, pr.D.get(), su.d_min, su.d_max};
    // Under the object, short gap-filling lines are kept (unless they run along the rim):
    // where a thin band of the object overhangs the support's rim, they carry its perimeter.
    StreamlineInput in;
    in.carried = carried_lines(p, carry);
    in.boundary_seeds = p.seeds;
    in.short_fill_cells = &p.in_e;
    sl = place_streamlines_seeded(p.B, sp, p.dom, std::move(in), su.sopt, &st);
  }
  Lines trimmed = trimmed_lines(su, p, sl, out.rep);
  if (su.opt.grazing_min_angle_deg > 0 && !pr.perimeters.empty()) {
    out.rep.grazing_cut = detail::cut_grazing(pr.perimeters, carry, su.gopt, trimmed);
    if (out.rep.grazing_cut > 0) {
      out.rep.line_length_mm = 0;
      for (const auto& l : trimmed) out.rep.line_length_mm += polyline_length(l);
    }
  }
  if (su.opt.strict_d_max) {
    Lines cover = cover_gaps(su, pr, trimmed, out.rep);
    if (phase) phase->extras.insert(phase->extras.end(), cover.begin(), cover.end());  // carried as the other new lines
    std::move(cover.begin(), cover.end(), std::back_inserter(trimmed));
  }
  out.phase = std::move(phase);
  fill_bare_islands(su, p, trimmed, out.rep);
  out.rep.lines = trimmed.size();
  out.rep.carried = st.carried;
  out.rep.gap_fill_lines += st.gap_fill_lines;  // cover_gaps counted its own
  out.rep.dropped_short += st.dropped_short;
  out.rep.dropped_length_mm += st.dropped_length_mm;
  out.rep.healed = st.healed;
  for (int k = 0; k < kStopReasons; ++k) out.rep.stops[k] = st.stops[k];
  out.lines = std::move(trimmed);
  if (want_debug) out.streamlines = std::move(sl);
}

}  // namespace curvy::curvy_phase

// Phase 1 of the curvy pattern (layer_state.hpp): the Q-independent fields of a support
// layer, and the setup every phase reads.
#include <algorithm>

#include "curvy/core/vec.hpp"
#include "curvy/path/path_helpers.hpp"
#include "curvy/toolpath/curvy/layer_state.hpp"
#include "curvy/toolpath/curvy/stripes.hpp"
#include "curvy/toolpath/detail/layer_parts.hpp"

namespace curvy::curvy_phase {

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

Lines object_perimeters(const LayerToolpaths& layer) {
  Lines out;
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

Lines thin_centrelines(const LayerFields& f) {
  Lines out;
  for (const auto& isl : f.thin_of)
    for (const ExtrusionPath& e : isl) {
      std::vector<Vec2d> v;
      for (const geo::Point& q : e.points) v.push_back(geo::to_vec(q));
      if (v.size() >= 2) out.push_back(std::move(v));
    }
  return out;
}

Setup make_setup(const SupportResult& support, const CurvyOptions& opt, double max_q) {
  Setup su{support, opt, 0, 0, 0, 0, 0, 0, {}, {}, {}, {}, nullptr};
  su.w = opt.print.width_mm;
  su.contact_r = (su.w + opt.perimeter_width_mm) / 2 + 0.02;
  su.d_max = opt.print.d_max_mm;
  su.d_min = curvy_d_min(opt);
  su.phase_h = phase_lattice_mm(d_sep_of(std::clamp(max_q, 0.0, 1.0), su.d_min, su.d_max));
  su.gap = support.top_gap_layers;
  su.fopt.transition_width_mm = opt.transition_width_mm;
  su.fopt.representation = opt.representation;
  su.fopt.s_normal_band = opt.placement == CurvyPlacement::Streamlines;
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

namespace {

// B^i on the fields' grid (Sec. 3.4.1): perpendicular to ∂E^i, along the object's infill
// lines f inside E^i (alternating by 90° where the layer carries none).
BidirectionalField layer_field(const Setup& su, size_t i, const geo::RasterGrid& g, const std::vector<geo::Path>& fill_lines) {
  const SupportLayer& L = su.support.layers[i];
  const double turn = (su.t_layer(i) % 2) ? 90.0 : 0.0;
  const InfillDirections f = infill_directions(L.E, fill_lines, deg_to_rad(su.opt.infill_angle_deg + turn),
                                               deg_to_rad(su.opt.infill_angle_deg));
  return BidirectionalField(g, L.S, L.E, f, su.fopt);
}

geo::RasterGrid field_grid(const Setup& su, size_t i) {
  return geo::RasterGrid::covering(geo::bbox(su.support.layers[i].S), su.opt.cell_mm, 2 * su.opt.cell_mm);
}

}  // namespace

BidirectionalField layer_field_only(const Setup& su, size_t i, const std::vector<geo::Path>& fill_lines) {
  return layer_field(su, i, field_grid(su, i), fill_lines);
}

std::shared_ptr<const LayerFields> layer_fields(const Setup& su, size_t i, const std::vector<geo::Path>& fill_lines) {
  auto p = std::make_shared<LayerFields>();
  const SupportLayer& L = su.support.layers[i];
  const CurvyOptions& opt = su.opt;
  p->i = i;
  if (su.domains) {
    p->inner = su.domains->inner[i];
    p->line_dom = su.domains->line[i];
  } else {
    p->inner = geo::offset_ex(L.S, -su.w / 2);
  }
  p->inner_of = detail::split_by_island(L.S, p->inner);
  {
    const auto [base, top] = support_styles(L, opt.print);
    for (size_t k = 0; k < L.S.size(); ++k)
      append_thin_support(L.S[k], p->inner_of[k], L, su.w, base, top, p->thin_of.emplace_back());
  }
  if (p->inner.empty()) return p;
  p->C_inner = geo::intersection_ex(p->inner, L.C);
  p->g = field_grid(su, i);
  p->dom = geo::rasterize(p->g, p->inner);
  p->in_e = geo::rasterize(p->g, L.E);
  p->in_free = geo::rasterize(p->g, L.E_free);
  for (size_t c = 0; c < p->in_e.size(); ++c) {
    p->in_e[c] = p->in_e[c] && p->dom[c];
    p->in_free[c] = p->in_free[c] && p->in_e[c];
  }
  size_t ne = 0;
  for (uint8_t v : p->in_e) ne += v;
  p->e_area = double(ne) * p->g.cell * p->g.cell;  // E^i inside the line domain, on the grid
  p->B = layer_field(su, i, p->g, fill_lines);
  p->seeds = detail::boundary_seeds(L.E, 0.5 * su.d_max);
  return p;
}

}  // namespace curvy::curvy_phase

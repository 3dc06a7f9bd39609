#include "curvy/print/perimeters.hpp"

#include "curvy/print/detail/geom.hpp"

namespace curvy {

namespace {
// PrusaSlicer's INSET_OVERLAP_TOLERANCE: a loop is kept where the region is at
// least (1 - 0.2) spacing wide; thinner parts are dropped by the opening.
constexpr double kInsetOverlapTolerance = 0.2;
}  // namespace

IslandPerimeters make_island_perimeters(const geo::ExPolygon& island, const PerimeterParams& p) {
  using print_detail::flow_spacing_mm;
  IslandPerimeters out;
  const geo::ExPolygons slice{island};
  const double s_ext = flow_spacing_mm(p.external_width_mm, p.height_mm);
  const double s = flow_spacing_mm(p.width_mm, p.height_mm);
  const double s_solid = flow_spacing_mm(p.solid_infill_width_mm, p.height_mm);
  const double min_spacing = s * (1.0 - kInsetOverlapTolerance);

  geo::ExPolygons last = slice;
  for (int d = 0; d < p.loops; ++d) {
    geo::ExPolygons next;
    if (d == 0) {
      next = geo::offset_ex(last, -p.external_width_mm / 2);
    } else {
      // Between the external and the first inner loop PrusaSlicer uses the mean spacing.
      const double dist = d == 1 ? 0.5 * (s_ext + s) : s;
      next = geo::offset_ex(geo::offset_ex(last, -(dist + min_spacing / 2)), min_spacing / 2);
    }
    if (next.empty()) break;
    out.loops.push_back(next);
    last = std::move(next);
  }
  out.travel_area = out.loops.empty() ? slice : out.loops.front();
  if (out.loops.empty()) {
    // No perimeters asked: all infill. Too thin for any perimeter: PrusaSlicer
    // would gap-fill; we leave it empty.
    if (p.loops <= 0) out.infill_area = slice;
    return out;
  }
  const double inset = (out.loops.size() == 1 ? s_ext : s) / 2;
  const double overlap = p.infill_overlap * (inset + s_solid / 2);
  const double min_infill_spacing = s_solid * (1.0 - kInsetOverlapTolerance);
  out.infill_area = geo::offset_ex(geo::offset_ex(last, -(inset - overlap + min_infill_spacing / 2)),
                                   min_infill_spacing / 2);
  return out;
}

}  // namespace curvy

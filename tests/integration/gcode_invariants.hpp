#pragma once
// The G-code invariants every end-to-end run must satisfy, shared by the
// end-to-end tests (test_end_to_end.cpp) and the support pattern tests
// (toolpath/test_curvy_models.cpp): layer count, extrusions inside the bed and
// inside their layer's slice (support moves inside their layer's support
// polygons instead), closed perimeters, E per mm from the bead formula,
// temperatures set before the first extrusion, retractions balanced.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "curvy/gcode/reader.hpp"
#include "curvy/gcode/writer.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/pipeline/slice_job.hpp"
#include "curvy/print/object_print.hpp"
#include "curvy/settings/settings.hpp"
#include "curvy/slicing/slicer.hpp"

namespace curvy::test {

/// An extrusion moves in XY while pushing filament; E-only moves are retractions.
inline bool is_extrusion(const GcodeMove& m) { return m.e > 1e-9 && m.xy_length() > 1e-9; }
inline bool is_support_type(const std::string& type) { return type.rfind("Support", 0) == 0; }

/// `layers` are the object's slices (re-computed independently of the job);
/// `support_S` (one per layer, may be null when the run has no supports) are
/// the support polygons S^i: support moves must lie in them, object moves in the slice.
inline void check_gcode_invariants(const ParsedGcode& gcode, const SliceJobResult& result, const Settings& s,
                                   const std::vector<SliceLayer>& layers,
                                   const std::vector<geo::ExPolygons>* support_S = nullptr) {
  const auto& moves = gcode.moves;

  // Layer count: the schedule's, less layers with nothing to print (as PrusaSlicer
  // does, e.g. a top sliver thinner than one perimeter); those can only be at the top.
  ASSERT_FALSE(layers.empty());
  const auto toolpaths = generate_object_toolpaths(layers, print_options(s));
  size_t printable = 0;
  for (const auto& l : toolpaths) printable += l.groups.empty() ? 0 : 1;
  EXPECT_EQ(gcode.layer_z.size(), printable);
  EXPECT_EQ(result.gcode.layers, printable);
  EXPECT_LE(layers.size() - printable, 2u) << "only slivers at the top may vanish";
  for (size_t i = 0; i < gcode.layer_z.size(); ++i)
    ASSERT_NEAR(gcode.layer_z[i], layers[i].print_z, 1e-3) << "layer " << i;

  // Temperatures before the first extrusion.
  size_t first_extrusion = moves.size();
  for (size_t i = 0; i < moves.size(); ++i)
    if (is_extrusion(moves[i])) { first_extrusion = i; break; }
  ASSERT_LT(first_extrusion, moves.size());
  bool nozzle_wait = false, bed_set = false;
  for (const auto& c : gcode.commands) {
    if (c.before_move > first_extrusion) break;
    if (c.code == "M109" && c.value > 150) nozzle_wait = true;
    if ((c.code == "M190" || c.code == "M140") && c.value > 0) bed_set = true;
  }
  EXPECT_TRUE(nozzle_wait) << "M109 before the first extrusion";
  EXPECT_TRUE(bed_set);

  // Offset slices once per layer: extrusion centrelines may reach w/2 past the
  // slice (they never should) plus a tolerance for simplification and rounding.
  std::vector<geo::ExPolygons> allowed(layers.size()), allowed_support(layers.size());
  for (size_t i = 0; i < layers.size(); ++i) {
    allowed[i] = geo::offset_ex(layers[i].regions, 0.05);
    if (support_S && i < support_S->size()) allowed_support[i] = geo::offset_ex((*support_S)[i], 0.05);
  }
  const double bed_tol = 1e-3;
  size_t outside = 0, checked = 0, bad_e = 0, support_outside = 0, support_checked = 0;
  double filament = 0, e_only = 0;
  for (const auto& m : moves) {
    filament += m.e;
    if (m.xy_length() <= 1e-9 && std::abs(m.to.z - m.from.z) <= 1e-9) e_only += m.e;
    if (!m.extrudes()) continue;
    if (m.xy_length() <= 1e-9) continue;  // an un-retraction
    ASSERT_FALSE(m.type.empty()) << "line " << m.line << ": extrusion without ;TYPE:";
    ASSERT_GE(m.layer, 0);
    ASSERT_LT(size_t(m.layer), layers.size());
    EXPECT_NEAR(m.to.z, layers[size_t(m.layer)].print_z, 1e-3) << "line " << m.line;
    for (const Vec3d& p : {m.from, m.to}) {
      ASSERT_TRUE(p.x >= -bed_tol && p.x <= s.printer.bed_x + bed_tol && p.y >= -bed_tol &&
                  p.y <= s.printer.bed_y + bed_tol)
          << "line " << m.line << " outside the bed";
    }
    const double len = m.xy_length();
    const double expected = filament_per_mm(m.width_mm, m.height_mm, s.printer.filament_diameter);
    if (std::abs(m.e / len - expected) > 0.01 * expected + 1e-5 / len) ++bad_e;
    if (m.type == "Skirt/Brim") continue;
    const Vec3d mid = (m.from + m.to) * 0.5;
    if (is_support_type(m.type)) {
      EXPECT_TRUE(support_S != nullptr) << "line " << m.line << ": support in a run without supports";
      ++support_checked;
      if (!geo::contains(allowed_support[size_t(m.layer)], geo::to_point({mid.x, mid.y}))) ++support_outside;
      continue;
    }
    ++checked;
    if (!geo::contains(allowed[size_t(m.layer)], geo::to_point({mid.x, mid.y}))) ++outside;
  }
  EXPECT_EQ(bad_e, 0u) << "moves whose E per mm differs from the bead formula";
  EXPECT_LE(outside, checked / 2000) << outside << " of " << checked << " extrusions outside their slice";
  EXPECT_EQ(support_outside, 0u) << support_outside << " of " << support_checked
                                 << " support extrusions outside their layer's support polygons";
  // Retractions and un-retractions balance (the last one before the end template may stay).
  EXPECT_LE(std::abs(e_only), s.print.retract_length + 1e-6);
  EXPECT_NEAR(filament, result.gcode.filament_mm, 1e-3 * result.gcode.filament_mm + s.print.retract_length);

  // Perimeters closed: each maximal run of consecutive extruding moves of type
  // External perimeter ends where it started.
  size_t loops = 0, open_loops = 0;
  for (size_t i = 0; i < moves.size();) {
    if (!(is_extrusion(moves[i]) && moves[i].type == "External perimeter")) { ++i; continue; }
    size_t j = i;
    while (j + 1 < moves.size() && is_extrusion(moves[j + 1]) && moves[j + 1].type == "External perimeter" &&
           std::hypot(moves[j + 1].from.x - moves[j].to.x, moves[j + 1].from.y - moves[j].to.y) < 1e-6)
      ++j;
    ++loops;
    if (std::hypot(moves[j].to.x - moves[i].from.x, moves[j].to.y - moves[i].from.y) > 0.002) ++open_loops;
    i = j + 1;
  }
  EXPECT_GT(loops, layers.size() / 2);
  EXPECT_EQ(open_loops, 0u);
}

}  // namespace curvy::test

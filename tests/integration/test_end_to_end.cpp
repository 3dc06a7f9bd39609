// Mesh -> G-code end to end over every shared model, parsed back and checked
// for meaning: layer count, extrusions inside the bed and inside their layer's
// slice, closed perimeters, E per mm from the bead formula, temperatures set
// before the first extrusion, no extrusion on travel (gcode_invariants.hpp,
// shared with the support pattern tests).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "curvy/gcode/reader.hpp"
#include "curvy/gcode/writer.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/pipeline/slice_job.hpp"
#include "curvy/print/object_print.hpp"
#include "curvy/settings/schema.hpp"
#include "curvy/slicing/slicer.hpp"
#include "gcode_invariants.hpp"
#include "test_support.hpp"

using namespace curvy;

namespace {

Settings settings_for(const curvy::test::ModelCase& mc) {
  Settings s;
  s.model.scale = mc.scale;
  s.model.up = mc.up == UpAxis::Y ? ModelUp::Y : ModelUp::Z;
  s.print.skirt_loops = 1;  // exercise the skirt too
  return s;
}

struct ModelRun {
  Settings settings;
  ParsedGcode gcode;
  SliceJobResult result;
  std::vector<SliceLayer> layers;  ///< the object's slices, re-computed independently
};

ModelRun run_model(const curvy::test::ModelCase& mc) {
  ModelRun r;
  r.settings = settings_for(mc);
  const auto dir = curvy::test::temp_dir("e2e");
  const auto out = dir / "out.gcode";
  r.result = run_slice_job(mc.path(), r.settings, out);
  r.gcode = parse_gcode_file(out);
  SliceJobResult tmp;
  const TriangleMesh mesh = load_placed_mesh(mc.path(), r.settings, tmp);
  r.layers = slice_mesh(mesh, slice_options(r.settings)).layers;
  std::filesystem::remove_all(dir);
  return r;
}

}  // namespace

class EndToEnd : public ::testing::TestWithParam<curvy::test::ModelCase> {};

TEST_P(EndToEnd, GcodeInvariants) {
  const ModelRun r = run_model(GetParam());
  curvy::test::check_gcode_invariants(r.gcode, r.result, r.settings, r.layers);
}

INSTANTIATE_TEST_SUITE_P(Shared, EndToEnd, ::testing::ValuesIn(curvy::test::shared_model_suite()),
                         curvy::test::model_case_name);

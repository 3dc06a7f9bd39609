// Invariants of slicing over every shared model: closed meshes give closed
// contours, and the layers' areas integrate to the mesh volume.
#include <gtest/gtest.h>

#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/slicing/slicer.hpp"
#include "test_support.hpp"

using namespace curvy;

class SliceModels : public ::testing::TestWithParam<curvy::test::ModelCase> {};

TEST_P(SliceModels, AreasIntegrateToVolumeAndContoursClose) {
  const auto& mc = GetParam();
  TriangleMesh mesh = load_mesh(mc.path());
  validate_and_repair(mesh, mc.file);
  PlacementOptions po;
  po.scale = mc.scale;
  po.up = mc.up;
  place_on_bed(mesh, po);
  SliceOptions so;
  so.simplify_tolerance_mm = 0;  // measure the exact cut
  so.min_area_mm2 = 0;
  const auto res = slice_mesh(mesh, so);
  EXPECT_EQ(res.report.open_chains_closed, 0u) << "closed meshes give closed contours";
  double vol = 0;
  for (const auto& l : res.layers) vol += geo::area_mm2(l.regions) * l.height();
  // Mid-layer sampling is second-order accurate; 2% covers the thin first/last layers.
  EXPECT_NEAR(vol, mesh.volume(), 0.02 * mesh.volume()) << mc.file;
  const double h = mesh.bbox().size().z;
  EXPECT_EQ(res.layers.size(), layer_schedule(h, so).size());
}

INSTANTIATE_TEST_SUITE_P(Shared, SliceModels, ::testing::ValuesIn(curvy::test::shared_model_suite()),
                         curvy::test::model_case_name);

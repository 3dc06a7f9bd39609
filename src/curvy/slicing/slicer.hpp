#pragma once
// Mesh -> layer polygons. Layer i spans [bottom_z, print_z]; the first layer
// is first_layer_height thick, the others layer_height. Each layer is sliced
// at its mid-height (the usual slicer choice: the bead fills its whole height,
// so the middle is the best single sample of the wall).
//
// Degeneracy rules (how the plane meets the mesh):
//  - a vertex exactly on the plane is treated as lying infinitesimally above it
//    (symbolic perturbation), so no triangle yields a point-degenerate segment and
//    faces lying in the plane yield none; every crossing edge yields one point;
//  - segments are chained by the mesh edges they cross (topological chaining), so
//    chaining needs no distance tolerance on closed meshes;
//  - open chains (holes in the mesh) are joined to the nearest other open end within
//    `close_gap_mm`, or closed on themselves; each closed gap is counted in the report.
#include <cstddef>
#include <vector>

#include "curvy/core/progress.hpp"
#include "curvy/geometry/polygon.hpp"
#include "curvy/mesh/mesh.hpp"

namespace curvy {

struct SliceOptions {
  double first_layer_height_mm = 0.2;
  double layer_height_mm = 0.2;
  double close_gap_mm = 2.0;          ///< the farthest open chain ends that may be joined
  double min_area_mm2 = 0.01;         ///< islands and holes below this are dropped
  double simplify_tolerance_mm = 0.01;  ///< Douglas-Peucker tolerance on slice rings
  bool operator==(const SliceOptions&) const = default;
};

/// One sliced layer of the object.
struct SliceLayer {
  size_t index = 0;
  double bottom_z = 0;  ///< mm
  double print_z = 0;   ///< mm, the top of the layer (the nozzle height)
  double slice_z = 0;   ///< mm, where the mesh was cut
  geo::ExPolygons regions;
  double height() const { return print_z - bottom_z; }
};

struct SliceReport {
  size_t layers = 0;
  size_t open_chains_closed = 0;   ///< open contours (from holes in the mesh) that were closed
  size_t open_chains_dropped = 0;  ///< open fragments too small to close
};

struct SliceResult {
  std::vector<SliceLayer> layers;
  SliceReport report;
};

/// Number of layers and their heights for a model of height `height_mm`
/// (the last layer is kept when its mid-height is inside the model).
std::vector<SliceLayer> layer_schedule(double height_mm, const SliceOptions& opt);

/// Slices a placed mesh (build coordinates, bottom at z = 0). Parallel over layers.
SliceResult slice_mesh(const TriangleMesh& mesh, const SliceOptions& opt,
                       const Progress& progress = {});

}  // namespace curvy

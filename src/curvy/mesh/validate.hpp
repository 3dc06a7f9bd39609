#pragma once
// Mesh validation and repair: what is wrong with a mesh, what was fixed, and
// what cannot be printed. Rules:
//  - non-finite coordinates, no faces, or faces with out-of-range indices are fatal;
//  - degenerate faces (repeated vertex index or zero area) and duplicate faces are removed,
//    except zero-area slivers whose removal would open a hole (kept and reported);
//    "zero area" is area < kZeroAreaRel * bbox_diagonal^2 (relative to the model scale);
//  - faces whose orientation disagrees with their shell's majority are flipped; a
//    closed shell is oriented by nesting depth (how many closed shells contain
//    it): at even depth it is turned to face outwards; at odd depth an inward
//    shell is a cavity (kept), an outward one is left (a union, not a hole);
//  - boundary and non-manifold edges are reported (the slicer closes open contours).
#include <cstddef>
#include <string>
#include <vector>

#include "curvy/mesh/mesh.hpp"

namespace curvy {

struct ValidationReport {
  size_t vertices = 0, faces = 0;
  size_t boundary_edges = 0;      ///< edges used by one face
  size_t non_manifold_edges = 0;  ///< edges used by more than two faces
  size_t degenerate_faces = 0;    ///< removed
  /// Zero-area faces kept because removing them would open the mesh (their
  /// edges are shared with exactly one other face each); reported only.
  size_t zero_area_faces_kept = 0;
  size_t duplicate_faces = 0;     ///< removed
  size_t flipped_faces = 0;       ///< reoriented to agree with their neighbours
  size_t inverted_shells = 0;     ///< closed shells turned inside out (against their nesting depth)
  size_t cavities = 0;            ///< closed shells at odd nesting depth facing inwards
  size_t shells = 0;              ///< connected components (by shared edges)
  bool closed() const { return boundary_edges == 0 && non_manifold_edges == 0; }
  /// One human-readable line per finding, empty when the mesh is clean.
  std::vector<std::string> messages() const;
};

/// Validates `mesh` in place, repairing what can be repaired. Throws
/// Error(BadInput) naming `source` (the file) and the element for fatal problems.
ValidationReport validate_and_repair(TriangleMesh& mesh, const std::string& source);

/// What welding merged that the file did not agree on.
struct WeldReport {
  /// Vertices dropped into an earlier one at the same position whose quality differs.
  size_t quality_conflicts = 0;
  Vec3d first_position;           ///< of the first conflict
  float first_kept = 0, first_dropped = 0;
  float largest_difference = 0;   ///< |kept - dropped| over all conflicts
};

/// Merges vertices with exactly equal coordinates (deterministic: first
/// occurrence wins, its quality included, order kept) and remaps faces and quality.
WeldReport weld_vertices(TriangleMesh& mesh);

}  // namespace curvy

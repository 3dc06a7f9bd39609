#pragma once
// The editable quality field Q in [0, 1] on the mesh vertices (paper Sec. 3.2):
// it starts as saliency and the user paints over it. Every edit is one entry
// on an undo/redo stack that stores only the vertices it changed (a compact
// diff), so the GUI can undo a brush stroke on a 1M-vertex mesh cheaply.
//
// Coarse meshes (CAD exports: a few long triangles) have no vertices where the
// user paints, so a dab may first refine the mesh under its rim (BrushStroke::
// refine_edge, curvy/mesh/refine.hpp): the surface stays the same, the mesh
// closed and manifold, and Q at a new vertex is interpolated along the edge it
// splits, so the piecewise-linear field is unchanged until the brush paints it.
// The undo step of such a stroke holds the mesh change too: undo removes the
// new vertices and faces with the values, redo puts them back.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "curvy/mesh/mesh.hpp"
#include "curvy/mesh/raycast.hpp"
#include "curvy/mesh/topology.hpp"

namespace curvy {

/// What a brush dab does to the vertices inside its sphere.
enum class BrushMode {
  Paint,   ///< move Q towards the brush value
  Erase,   ///< move Q towards 0
  Smooth   ///< move Q towards the mean of its 1-ring neighbours
};

/// How the brush weight fades from the centre (d = 0) to the radius (d = r).
enum class BrushFalloff {
  Constant,  ///< 1 everywhere inside
  Linear,    ///< 1 - d/r
  Smooth     ///< smoothstep: 1 - 3t^2 + 2t^3, t = d/r
};

/// What the brush reaches (PrusaSlicer's paint gizmo has both).
enum class BrushShape {
  Sphere,  ///< every vertex within `radius` of the centre, on any face
  Circle   ///< within `radius` of the view ray through the centre, on faces facing the camera only
};

/// "On overhangs only": a dab paints only faces that need support (mesh/overhang.hpp's rule)
/// in the build orientation, given here in the mesh's own coordinates.
struct OverhangFilter {
  Vec3d up{0, 0, 1};      ///< the build direction (+Z of the bed) in mesh coordinates, unit
  double phi_t_rad = 0;   ///< support.overhang_angle_deg
  double bed_level = 0;   ///< dot(lowest point, up): faces resting there need no support
  double bed_tol = 0;     ///< kOnBedTolMm in mesh units
};

/// One brush dab: a sphere (or a circle seen along view_dir) in mesh coordinates.
struct BrushStroke {
  Vec3d center;
  double radius = 1.0;                       ///< mm (mesh units)
  float value = 1.0f;                        ///< target Q for Paint
  double strength = 1.0;                     ///< 0..1: fraction of the way to the target per dab
  BrushFalloff falloff = BrushFalloff::Smooth;
  BrushMode mode = BrushMode::Paint;
  BrushShape shape = BrushShape::Sphere;
  Vec3d view_dir{0, 0, -1};                  ///< Circle: the direction the camera looks (unit)
  /// Circle: only faces seen from the camera, as PrusaSlicer's gizmo: a face is painted
  /// when a ray from a point of it towards the camera (along -view_dir) leaves the mesh
  /// without a hit, so a stroke does not reach through the model to the faces behind.
  bool visible_only = true;
  std::optional<OverhangFilter> overhangs_only;
  /// > 0: first split the faces the brush's rim crosses until their edges are at most this
  /// long (mesh units; the Studio uses radius / 3), so the stroke's edge is resolved there.
  double refine_edge = 0;
};

/// Bounds on the refinement under the brush; beyond them a dab paints the mesh as it is.
struct RefineLimits {
  size_t max_new_faces_per_stroke = 300000;  ///< per undo step (a stroke)
  size_t max_faces = 3000000;                ///< the mesh never grows beyond this
};

/// What the refinement of the last brush() call did.
struct RefineReport {
  size_t faces_added = 0, vertices_added = 0;
  double seconds = 0;
  /// Non-empty when a limit stopped it: what happened and what to do.
  std::string limit_message;
};

/// Q on the vertices of a mesh, with editing operations and undo/redo. Const
/// methods only read (no lazy caches), so one thread may query the field while
/// another does too; edits need the caller's exclusive access, as usual.
class QualityField {
 public:
  /// `values` empty means all 0. `baseline` is what reset_to_baseline()
  /// restores (usually the saliency); empty means `values`. Sizes must equal
  /// the vertex count (throws Error(BadInput) otherwise).
  QualityField(TriangleMesh mesh, std::vector<float> values = {}, std::vector<float> baseline = {});

  const TriangleMesh& mesh() const { return mesh_; }
  /// Changes whenever mesh() does (a refining dab, its undo or redo).
  uint64_t mesh_version() const { return mesh_version_; }
  /// Whether mesh() has been refined (it differs from the mesh the field was made with).
  bool mesh_refined() const { return mesh_.faces.size() != faces_at_start_; }
  const std::vector<float>& values() const { return q_; }
  /// What reset_to_baseline() restores (the saliency), per vertex of mesh().
  const std::vector<float>& baseline() const { return baseline_; }
  float value(size_t vertex) const { return q_[vertex]; }
  /// q_j = mean of the face's vertex values (eq. 1).
  std::vector<float> face_values() const;
  /// The mesh with `quality` set to the current values (for write_ply).
  TriangleMesh mesh_with_quality() const;

  // --- edits: each is one undo step (or part of the open group) and returns
  // the number of vertices whose value changed.
  size_t brush(const BrushStroke& stroke);
  /// The refinement of the last brush() call.
  const RefineReport& last_refinement() const { return refine_report_; }
  void set_refine_limits(const RefineLimits& l) { limits_ = l; }
  /// Flood fill over edge-adjacent faces whose normal is within max_angle_deg
  /// of the seed face's normal; sets their vertices to value.
  size_t fill_by_angle(size_t seed_face, double max_angle_deg, float value);
  /// The whole planar face the seed belongs to: corners within 1e-4 of the model's size of its
  /// plane, normals within 0.5 deg where a face is large enough to have a reliable one
  /// (detail/planar_region.hpp; thin triangles of a CAD export included).
  size_t fill_planar_face(size_t seed_face, float value);
  size_t invert();              ///< Q -> 1 - Q
  size_t reset_to_baseline();   ///< Q -> baseline (saliency)
  size_t clear(float value = 0.0f);
  /// Replaces every value (e.g. after loading); sizes must match.
  size_t set_values(const std::vector<float>& values, const std::string& name = "set");

  // --- selection queries (no edit), for the GUI's highlight; outside a stroke
  // (within an open group a refined mesh's topology is brought up to date at its end).
  std::vector<uint32_t> faces_by_angle(size_t seed_face, double max_angle_deg) const;
  std::vector<uint32_t> planar_face(size_t seed_face) const;

  // --- undo/redo
  /// Groups the edits until end_group() into one undo step (a brush drag).
  void begin_group(const std::string& name);
  void end_group();
  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  /// Position in the history: steps done so far, counting those dropped by the history
  /// limit (for a caller keeping other steps in the same timeline; dropping old steps
  /// does not move it).
  size_t undo_depth() const { return dropped_ + undo_.size(); }
  /// Name of the step undo() would revert ("" when none).
  std::string undo_name() const { return undo_.empty() ? std::string() : undo_.back().name; }
  bool undo();
  bool redo();
  /// Bytes held by the undo and redo stacks.
  size_t history_bytes() const;
  /// Oldest steps are dropped beyond this (default 256 MB).
  void set_history_limit_bytes(size_t bytes) { history_limit_ = bytes; }

 private:
  /// A refinement's change of the mesh: vertices and faces appended, some faces rewritten.
  struct MeshChange {
    uint32_t vertices_before = 0, faces_before = 0;
    std::vector<uint32_t> face_index;            ///< rewritten faces (< faces_before)
    std::vector<Face> face_before, face_after;
    std::vector<Vec3d> new_vertices;
    std::vector<float> new_q, new_baseline;      ///< the new vertices' values when they were made
    std::vector<Face> new_faces;
    size_t bytes() const;
  };
  struct Edit {
    std::string name;
    std::vector<uint32_t> index;
    std::vector<float> before, after;
    std::shared_ptr<const MeshChange> mesh;  ///< null: values only
    size_t bytes() const {
      return index.size() * (sizeof(uint32_t) + 2 * sizeof(float)) + name.size() + (mesh ? mesh->bytes() : 0);
    }
  };
  /// Refines under the dab (BrushStroke::refine_edge), recording the change in mesh_acc_.
  void refine_under(const BrushStroke& s);
  /// Closes mesh_acc_ into a MeshChange (null when nothing changed).
  std::shared_ptr<const MeshChange> take_mesh_change();
  /// Rebuilds what is derived from the mesh after it changed; after a refinement
  /// the topology only at the next reader (sync_topology), not after every dab.
  void mesh_changed(bool refined = false);
  void sync_topology();
  /// Writes new values for `idx`, recording the change; returns how many changed.
  size_t commit(const std::string& name, const std::vector<uint32_t>& idx, const std::vector<float>& vals);
  void push(Edit e);
  std::vector<uint32_t> flood(size_t seed_face, double max_angle_deg) const;
  void check_face(size_t f) const;
  /// The faces that may meet the stroke's sphere (or the circle's cylinder), ascending: a
  /// superset from the BVH plus every face made since it was built, so a dab costs what
  /// it touches and not the whole mesh.
  std::vector<uint32_t> faces_near(const BrushStroke& s);
  /// Builds the BVH when missing, stale (undo/redo moved faces) or far behind the refinement.
  void ensure_bvh();
  /// Circle with visible_only: whether a point of face f sees the camera along -view.
  bool face_visible(uint32_t f, const Vec3d& view);

  TriangleMesh mesh_;
  std::vector<float> q_, baseline_;
  std::vector<Edit> undo_, redo_;
  size_t history_limit_ = size_t(256) << 20;
  size_t dropped_ = 0;  ///< oldest steps dropped by the history limit
  // Open group: accumulated edit and vertex -> slot in it.
  bool grouping_ = false;
  Edit group_;
  std::unordered_map<uint32_t, size_t> group_slot_;
  // Derived from the mesh, rebuilt by every edit that changes it (mesh_changed)
  // and otherwise only read, so const methods are safe from several threads.
  // Within an open group the topology of a refined mesh is rebuilt only when an
  // edit reads it (smoothing, fills) and at end_group(): the selection queries
  // (faces_by_angle, planar_face) are for use outside a stroke.
  MeshTopology topo_;               ///< 1-rings (smoothing), faces across edges (fills)
  bool topo_stale_ = false;
  std::vector<Vec3d> unit_normal_;  ///< per face (fills, brush shape and filters)
  std::vector<uint32_t> opposite_;  ///< per side (refine.hpp), kept by the refinement
  uint64_t mesh_version_ = 0;
  size_t faces_at_start_ = 0;
  // The dab's spatial index and the circle's occlusion test: a BVH over a copy of the mesh
  // as it was when built. A refinement keeps the surface (faces are rewritten into parts
  // of themselves, new ones appended), so its boxes stay conservative for the faces it
  // knows and its rays see the same surface; faces appended since are checked one by one.
  // Undo and redo of a refinement mark it stale. Shared and never changed once built.
  struct Bvh {
    TriangleMesh mesh;
    std::unique_ptr<RayCaster> caster;
    uint32_t faces = 0;  ///< faces [0, faces) are in it
    double eps = 0;      ///< offset of the occlusion rays (a millionth of the model's size)
  };
  std::shared_ptr<const Bvh> bvh_;
  // The open mesh change (from the first refining dab of a step to its end).
  struct MeshAccum {
    bool open = false;
    uint32_t vertices_before = 0, faces_before = 0;
    std::vector<uint32_t> face_index;
    std::vector<Face> face_before;
    std::vector<float> new_q, new_baseline;
    std::unordered_map<uint32_t, size_t> slot;  ///< face -> index in face_index
  } mesh_acc_;
  RefineLimits limits_;
  RefineReport refine_report_;
  size_t stroke_faces_added_ = 0;  ///< by the open group
};

}  // namespace curvy

#pragma once
// The editable quality field Q in [0, 1] on the mesh vertices (paper Sec. 3.2):
// it starts as saliency and the user paints over it. Every edit is one entry
// on an undo/redo stack that stores only the vertices it changed (a compact
// diff), so the GUI can undo a brush stroke on a 1M-vertex mesh cheaply.
#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "curvy/mesh/mesh.hpp"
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

/// One brush dab: a sphere in mesh coordinates.
struct BrushStroke {
  Vec3d center;
  double radius = 1.0;                       ///< mm (mesh units)
  float value = 1.0f;                        ///< target Q for Paint
  double strength = 1.0;                     ///< 0..1: fraction of the way to the target per dab
  BrushFalloff falloff = BrushFalloff::Smooth;
  BrushMode mode = BrushMode::Paint;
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
  const std::vector<float>& values() const { return q_; }
  float value(size_t vertex) const { return q_[vertex]; }
  /// q_j = mean of the face's vertex values (eq. 1).
  std::vector<float> face_values() const;
  /// The mesh with `quality` set to the current values (for write_ply).
  TriangleMesh mesh_with_quality() const;

  // --- edits: each is one undo step (or part of the open group) and returns
  // the number of vertices whose value changed.
  size_t brush(const BrushStroke& stroke);
  /// Flood fill over edge-adjacent faces whose normal is within max_angle_deg
  /// of the seed face's normal; sets their vertices to value.
  size_t fill_by_angle(size_t seed_face, double max_angle_deg, float value);
  /// The whole planar face the seed belongs to (normal within 0.5 deg and in the seed's plane).
  size_t fill_planar_face(size_t seed_face, float value);
  size_t invert();              ///< Q -> 1 - Q
  size_t reset_to_baseline();   ///< Q -> baseline (saliency)
  size_t clear(float value = 0.0f);
  /// Replaces every value (e.g. after loading); sizes must match.
  size_t set_values(const std::vector<float>& values, const std::string& name = "set");

  // --- selection queries (no edit), for the GUI's highlight.
  std::vector<uint32_t> faces_by_angle(size_t seed_face, double max_angle_deg) const;
  std::vector<uint32_t> planar_face(size_t seed_face) const;

  // --- undo/redo
  /// Groups the edits until end_group() into one undo step (a brush drag).
  void begin_group(const std::string& name);
  void end_group();
  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  /// Steps on the undo stack (for a caller keeping other steps in the same timeline).
  size_t undo_depth() const { return undo_.size(); }
  /// Name of the step undo() would revert ("" when none).
  std::string undo_name() const { return undo_.empty() ? std::string() : undo_.back().name; }
  bool undo();
  bool redo();
  /// Bytes held by the undo and redo stacks.
  size_t history_bytes() const;
  /// Oldest steps are dropped beyond this (default 256 MB).
  void set_history_limit_bytes(size_t bytes) { history_limit_ = bytes; }

 private:
  struct Edit {
    std::string name;
    std::vector<uint32_t> index;
    std::vector<float> before, after;
    size_t bytes() const { return index.size() * (sizeof(uint32_t) + 2 * sizeof(float)) + name.size(); }
  };
  /// Writes new values for `idx`, recording the change; returns how many changed.
  size_t commit(const std::string& name, const std::vector<uint32_t>& idx, const std::vector<float>& vals);
  void push(Edit e);
  std::vector<uint32_t> flood(size_t seed_face, double max_angle_deg, double plane_tol) const;
  void check_face(size_t f) const;

  TriangleMesh mesh_;
  std::vector<float> q_, baseline_;
  std::vector<Edit> undo_, redo_;
  size_t history_limit_ = size_t(256) << 20;
  // Open group: accumulated edit and vertex -> slot in it.
  bool grouping_ = false;
  Edit group_;
  std::unordered_map<uint32_t, size_t> group_slot_;
  // Derived from the mesh, which never changes after construction: built
  // there, then only read, so const methods are safe from several threads.
  MeshTopology topo_;               ///< 1-rings (smoothing), faces across edges (fills)
  std::vector<Vec3d> unit_normal_;  ///< per face (fills)
};

}  // namespace curvy

#pragma once
// Where Q comes from (setting quality.source) and how it is stored: a PLY
// with a per-vertex `quality`, or a project file (JSON: model reference,
// quality values, settings) the GUI saves and reopens.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "curvy/mesh/mesh.hpp"
#include "curvy/quality/quality_field.hpp"
#include "curvy/settings/settings.hpp"

namespace curvy {

/// Writes the field's mesh with per-vertex `quality` (binary PLY, atomic).
void save_quality_ply(const QualityField& field, const std::filesystem::path& path);

/// Reads the per-vertex quality of a PLY (or any mesh file with quality) and
/// matches it to `mesh` vertex by vertex by position: `mesh` must be the model as
/// loaded and validated, in the model file's own coordinates (before placement),
/// which is how `curvy saliency` and the editor write quality files. The result is
/// indexed like mesh.vertices. Positions agree within 1e-6 of (bbox diagonal +
/// largest |coordinate|), enough for float32 and 6-digit ASCII files; the file may
/// list the vertices in another order. Throws Error(BadInput) naming the file when
/// it has no quality, another vertex count, or a vertex without a partner (the
/// first one is named with its position).
/// `notes` (when given) receives the reader's notes: a byte quality scaled, vertices at
/// one position with conflicting Q merged.
std::vector<float> load_quality_for(const TriangleMesh& mesh, const std::filesystem::path& quality_file,
                                    std::vector<std::string>* notes = nullptr);

/// Q and where it came from, for messages ("file", "saliency", "uniform").
struct QualitySource {
  std::vector<float> values;
  std::string source;
};

/// Q per quality.source: "file" = `quality_file` if given (matched as by
/// load_quality_for, so `mesh` must still be in the file's coordinates), else the mesh's own
/// quality (error when neither); "saliency"; "uniform" = uniform_value;
/// "auto" = quality_file, else the mesh's quality, else saliency.
QualitySource resolve_quality(const TriangleMesh& mesh, const QualitySettings& s,
                              const std::filesystem::path& quality_file = {});

/// A saved editing session.
struct Project {
  std::filesystem::path model;   ///< the mesh file (stored relative to the project file when possible)
  std::vector<float> quality;    ///< per vertex of the loaded (validated, unplaced) model, or of `mesh`
  Settings settings;
  /// The model refined under the brush (file coordinates, same surface as `model`):
  /// stored in the project because no file holds it; `quality` is per vertex of it.
  std::optional<TriangleMesh> mesh;
};

/// Writes JSON {"format": "curvy-project", "version": 1, "model", "quality",
/// "settings"} atomically; settings as settings_to_json. A refined mesh goes in
/// "mesh": {"vertices": [x, y, z, ...], "faces": [a, b, c, ...]} (doubles written
/// to round-trip exactly).
void save_project(const std::filesystem::path& path, const Project& p);
/// Reads a project; a relative model path is resolved against the project's folder.
/// A "mesh" is checked (indices in range, finite coordinates, Q per vertex).
/// Throws Error(BadInput) naming the file and the field at fault.
Project load_project(const std::filesystem::path& path);

}  // namespace curvy

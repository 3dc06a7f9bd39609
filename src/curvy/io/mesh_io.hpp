#pragma once
// Mesh files in and out: STL (ASCII and binary), OBJ, PLY (ASCII, binary
// little/big endian; per-vertex `quality` kept), 3MF (lib3mf). Readers weld
// vertices deterministically; validation is a separate step (mesh/validate.hpp).
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "curvy/mesh/mesh.hpp"

namespace curvy {

/// Limits on what a mesh file may make the reader allocate.
struct MeshReadOptions {
  /// Triangles at most, in every format (3MF: after components are expanded; `curvy --max-triangles`,
  /// the setting model.max_triangles). 20 million (~1 GB of mesh in memory) by default;
  /// a 3MF package whose declared model size could hold more (kMaxModelBytesPerTriangle
  /// bytes of XML per triangle) is refused before it is unpacked.
  size_t max_triangles = 20'000'000;
  /// Where the readers say how they read what the file did not say plainly (a quality
  /// stored as bytes, vertices that disagree, a file named for another format), one line
  /// per finding naming the file; null: not kept. The caller shows them to the user.
  std::vector<std::string>* notes = nullptr;
};

/// A 3MF model part (XML) of more than this many bytes per allowed triangle is refused
/// unread: real exports spend 60-120 bytes per triangle (its vertices included).
inline constexpr double kMaxModelBytesPerTriangle = 400;

/// Reads a mesh, choosing the format by content where it is plain (a binary STL's
/// size, zip magic for 3MF, "solid", "ply", OBJ keyword lines) and by extension
/// otherwise. A file whose content shows another format than its name is read as
/// what it is, with a note ("this looks like an OBJ file named .stl"); a gzip file
/// is refused with how to decompress it. Throws Error(BadInput) with the file
/// name, the line or byte offset and the element at fault; Error(Io) when the
/// file cannot be opened.
TriangleMesh load_mesh(const std::filesystem::path& path, const MeshReadOptions& opt = {});

/// Every reader refuses a file with more than opt.max_triangles triangles before
/// it stores them (the count of a binary STL or a PLY header is checked first).
TriangleMesh read_stl(const std::filesystem::path& path, const MeshReadOptions& opt = {});
TriangleMesh read_obj(const std::filesystem::path& path, const MeshReadOptions& opt = {});
TriangleMesh read_ply(const std::filesystem::path& path, const MeshReadOptions& opt = {});
TriangleMesh read_3mf(const std::filesystem::path& path, const MeshReadOptions& opt = {});

/// Binary little-endian PLY with a per-vertex float `quality` when the mesh has one. Atomic.
void write_ply(const TriangleMesh& mesh, const std::filesystem::path& path);
/// Binary STL. Atomic.
void write_stl(const TriangleMesh& mesh, const std::filesystem::path& path);

}  // namespace curvy

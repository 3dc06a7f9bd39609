#pragma once
// Mesh files in and out: STL (ASCII and binary), OBJ, PLY (ASCII, binary
// little/big endian; per-vertex `quality` kept), 3MF (lib3mf). Readers weld
// vertices deterministically; validation is a separate step (mesh/validate.hpp).
#include <filesystem>

#include "curvy/mesh/mesh.hpp"

namespace curvy {

/// Reads a mesh, choosing the format by content where possible (STL binary vs
/// ASCII) and by extension otherwise. Throws Error(BadInput) with the file
/// name, the line or byte offset and the element at fault; Error(Io) when the
/// file cannot be opened.
TriangleMesh load_mesh(const std::filesystem::path& path);

TriangleMesh read_stl(const std::filesystem::path& path);
TriangleMesh read_obj(const std::filesystem::path& path);
TriangleMesh read_ply(const std::filesystem::path& path);
TriangleMesh read_3mf(const std::filesystem::path& path);

/// Binary little-endian PLY with a per-vertex float `quality` when the mesh has one. Atomic.
void write_ply(const TriangleMesh& mesh, const std::filesystem::path& path);
/// Binary STL. Atomic.
void write_stl(const TriangleMesh& mesh, const std::filesystem::path& path);

}  // namespace curvy

#pragma once
// The reference 3MF reader for tests: lib3mf 1.8's C interface, as Curvy's
// reader was until it moved to libzip + expat. Build items with their
// transforms, components expanded recursively, meshes merged, the model's unit
// applied, vertices welded; no limits. Throws std::runtime_error on failure.
#include <filesystem>

#include "curvy/mesh/mesh.hpp"

namespace curvy::test {

TriangleMesh read_3mf_with_lib3mf(const std::filesystem::path& path);

}  // namespace curvy::test

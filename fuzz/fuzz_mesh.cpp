// libFuzzer target for one mesh reader, chosen at build time by CURVY_FUZZ_EXT
// (".stl", ".obj", ".ply", ".3mf"): load_mesh, then validation and repair, as
// the CLI runs them. A limit of 2M triangles keeps one input's work bounded.
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = curvy::fuzz::scratch_file(data, size, CURVY_FUZZ_EXT);
  try {
    curvy::MeshReadOptions opt;
    opt.max_triangles = 2'000'000;
    curvy::TriangleMesh m = curvy::load_mesh(path, opt);
    curvy::validate_and_repair(m, path.string());
  } catch (const curvy::Error&) {
  }
  return 0;
}

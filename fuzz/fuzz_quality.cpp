// libFuzzer target for the quality PLY reader (load_quality_for): the input is a
// quality file for a fixed model, the tetrahedron of the seeds (fuzz/corpus/quality/),
// so the matching of file vertices to model vertices by position is reached too.
#include "curvy/quality/quality_io.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const curvy::TriangleMesh model = [] {
    curvy::TriangleMesh m;
    m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    return m;
  }();
  const auto path = curvy::fuzz::scratch_file(data, size, ".ply");
  try {
    curvy::load_quality_for(model, path);
  } catch (const curvy::Error&) {
  }
  return 0;
}

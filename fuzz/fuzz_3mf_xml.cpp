// libFuzzer target for the 3MF model XML alone (no zip): the input is the
// root model part (3D/3dmodel.model), read as read_3mf reads it from a package,
// then validated and repaired as the CLI does. A limit of 2M triangles keeps
// one input's work bounded.
#include <string_view>

#include "curvy/core/error.hpp"
#include "curvy/io/detail/threemf.hpp"
#include "curvy/mesh/validate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    curvy::MeshReadOptions opt;
    opt.max_triangles = 2'000'000;
    curvy::TriangleMesh m = curvy::io_detail::read_3mf_model_xml(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.model", opt);
    curvy::validate_and_repair(m, "fuzz.model");
  } catch (const curvy::Error&) {
  }
  return 0;
}

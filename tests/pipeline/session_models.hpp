#pragma once
// Models the pipeline tests run a Session on.

#include <string>

#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/pipeline/session.hpp"
#include "test_support.hpp"

namespace curvy::test {

/// A shared model (by file name in shared/models), loaded and repaired as the CLI does.
inline SessionModel shared_session_model(const std::string& name) {
  SessionModel m;
  const auto file = shared_models_dir() / name;
  m.mesh = load_mesh(file);
  validate_and_repair(m.mesh, file.string());
  return m;
}

/// PrusaSlicer's low-poly bunny (about 16 mm tall at scale 0.15): overhangs under the
/// chin and the tail.
inline SessionModel bunny_lowpoly_model() { return shared_session_model("bunny_lowpoly.stl"); }

}  // namespace curvy::test

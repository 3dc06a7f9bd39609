#pragma once
// Models the pipeline tests run a Session on.

#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/pipeline/session.hpp"
#include "test_support.hpp"

namespace curvy::test {

/// PrusaSlicer's low-poly bunny (about 16 mm tall at scale 0.15): overhangs under the
/// chin and the tail; loaded and repaired as the CLI does.
inline SessionModel bunny_lowpoly_model() {
  SessionModel m;
  const auto file = shared_models_dir() / "bunny_lowpoly.stl";
  m.mesh = load_mesh(file);
  validate_and_repair(m.mesh, file.string());
  return m;
}

}  // namespace curvy::test

// Golden digests of our own output: for every shared model, a digest of each
// layer's support path groups and object paths, and the curvy pattern's report
// totals, compared with tests/goldens/<model>.golden. A refactor leaves them
// unchanged; a change of output regenerates them (scripts/update-goldens) in the
// same commit and says why. README.md in this folder says when and how.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/pipeline/session.hpp"
#include "test_support.hpp"

using namespace curvy;
namespace fs = std::filesystem;

namespace {

/// FNV-1a, 64 bits: stable across machines and runs (std::hash is not).
struct Digest {
  uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  void i64(int64_t v) { bytes(&v, sizeof v); }
  /// A quantity in mm or mm/s, to 1e-4 (the writer prints less).
  void q(double v) { i64(std::llround(v * 1e4)); }
};

void digest_groups(Digest& d, const std::vector<PathGroup>& groups) {
  d.i64(int64_t(groups.size()));
  for (const PathGroup& g : groups) {
    d.i64(int64_t(g.paths.size()));
    for (const ExtrusionPath& p : g.paths) {
      d.i64(int64_t(p.role));
      d.i64(p.closed ? 1 : 0);
      d.q(p.width_mm);
      d.q(p.height_mm);
      d.q(p.speed_mm_s);
      d.i64(int64_t(p.points.size()));
      for (const geo::Point& pt : p.points) {
        d.i64(int64_t(pt.X));
        d.i64(int64_t(pt.Y));
      }
    }
  }
}

std::string hex(uint64_t h) {
  std::ostringstream s;
  s << std::hex << std::setw(16) << std::setfill('0') << h;
  return s.str();
}

/// The settings every golden is made with: the support-comparison settings
/// (0.2 mm layers, d_max 2, curvy supports, Q = 0 uniform), the model's placement.
Settings golden_settings(const test::ModelCase& m) {
  Settings s;
  s.model.scale = m.scale;
  s.model.up = m.up == UpAxis::Y ? ModelUp::Y : ModelUp::Z;
  s.support.mode = SupportMode::Curvy;
  s.quality.source = QualitySourceKind::Uniform;
  s.quality.uniform_value = 0.0;
  return s;
}

/// The golden text of one model: a header, the report totals, one line per layer.
std::string golden_text(const test::ModelCase& m) {
  SessionModel model;
  model.mesh = load_mesh(m.path());
  validate_and_repair(model.mesh, m.path().string());
  Session session(std::move(model), golden_settings(m));
  session.keep_incremental_state(false);
  session.ensure(Step::SupportPattern);
  const auto object = session.object_toolpaths();
  const auto support = session.support_paths();
  std::ostringstream out;
  out << "# " << m.file << " x" << m.scale << " up " << (m.up == UpAxis::Y ? "y" : "z")
      << ", support.mode=curvy, quality uniform 0, other settings default\n";
  const CurvyLayerReport t = support->curvy.total();
  out << std::fixed << std::setprecision(3);
  out << "report lines=" << t.lines << " carried=" << t.carried << " gap_fill=" << t.gap_fill_lines
      << " dropped_short=" << t.dropped_short << " paths=" << t.paths << " paths_joined=" << t.paths_joined
      << " grazing_cut=" << t.grazing_cut << " zigzag_islands=" << t.zigzag_islands
      << " connectors_straight=" << t.connectors_straight << " connectors_boundary=" << t.connectors_boundary
      << " line_length_mm=" << t.line_length_mm << "\n";
  out << "layers " << object->layers.size() << "\n";
  for (size_t i = 0; i < object->layers.size(); ++i) {
    Digest o, s;
    digest_groups(o, object->layers[i].groups);
    const bool has_support = i < support->groups.size() && support->groups[i];
    if (has_support) digest_groups(s, *support->groups[i]);
    out << "L" << i << " object=" << hex(o.h) << " support=" << (has_support ? hex(s.h) : "-") << "\n";
  }
  return out.str();
}

fs::path golden_path(const test::ModelCase& m) {
  std::string n = m.file;
  for (auto& c : n)
    if (c == '.') c = '_';
  return fs::path(CURVY_GOLDENS_DIR) / (n + ".golden");
}

/// The first lines where two golden texts differ, for the failure message.
std::string first_differences(const std::string& want, const std::string& got, int max_lines = 8) {
  std::istringstream a(want), b(got);
  std::string la, lb, msg;
  int shown = 0, line = 0, differing = 0;
  while (true) {
    const bool ha = bool(std::getline(a, la)), hb = bool(std::getline(b, lb));
    if (!ha && !hb) break;
    ++line;
    if (ha && hb && la == lb) continue;
    ++differing;
    if (shown++ < max_lines)
      msg += "  line " + std::to_string(line) + ":\n    golden: " + (ha ? la : "<none>") +
             "\n    now:    " + (hb ? lb : "<none>") + "\n";
  }
  return std::to_string(differing) + " line(s) differ\n" + msg;
}

class Goldens : public ::testing::TestWithParam<test::ModelCase> {};

TEST_P(Goldens, OutputMatchesTheDigest) {
  const test::ModelCase& m = GetParam();
  const std::string got = golden_text(m);
  const fs::path file = golden_path(m);
  if (const char* u = std::getenv("CURVY_UPDATE_GOLDENS"); u && std::string(u) == "1") {
    std::ofstream(file, std::ios::binary) << got;
    GTEST_SKIP() << "wrote " << file;
  }
  const std::string want = test::read_file(file);
  ASSERT_FALSE(want.empty()) << file << " is missing: run scripts/update-goldens";
  EXPECT_TRUE(want == got) << m.file << ": the output differs from " << file << ". "
                           << first_differences(want, got)
                           << "If the change of output is meant, run scripts/update-goldens and say why in the commit.";
}

INSTANTIATE_TEST_SUITE_P(SharedModels, Goldens, ::testing::ValuesIn(test::shared_model_suite()),
                         test::model_case_name);

}  // namespace

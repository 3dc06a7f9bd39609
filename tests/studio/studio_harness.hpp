#pragma once
// Running Curvy Studio under Xvfb from a test: a JSON script of UI actions, the
// exit code and output back, and the PNGs it wrote.
#include <stb/stb_image.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace curvy::test {

inline bool have_xvfb() { return std::system("command -v xvfb-run >/dev/null 2>&1") == 0; }

/// In a test body: skips the test when xvfb-run is not installed.
#define CURVY_SKIP_WITHOUT_XVFB() \
  if (!::curvy::test::have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed (scripts/install-deps installs xvfb)"

/// As run_command, again once when Xvfb could not start (another test, or another
/// user's, took the display xvfb-run -a had picked).
inline CliResult run_shell(const std::string& cmd) {
  CliResult r = run_command(cmd);
  if (r.code != 0 && r.out.find("xvfb-run: error") != std::string::npos) r = run_command(cmd);
  return r;
}

/// Runs the Studio with `script` under Xvfb (`env` before it, `args` after it); exit code and output.
inline CliResult run_studio(const std::filesystem::path& script, const std::string& env = "",
                            const std::string& args = "") {
  return run_shell("ulimit -c 0; " + env + " LIBGL_ALWAYS_SOFTWARE=1 xvfb-run -a -s \"-screen 0 1280x800x24\" \"" +
                   std::string(CURVY_STUDIO_PATH) + "\" --script \"" + script.string() + "\" " + args + " 2>&1");
}

inline std::filesystem::path write_script(const std::filesystem::path& dir, const nlohmann::json& actions,
                                          const std::string& name = "script.json") {
  const std::filesystem::path p = dir / name;
  std::ofstream(p) << actions.dump(2);
  return p;
}

inline nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) return nlohmann::json();
  return nlohmann::json::parse(in, nullptr, false);
}

struct Png {
  int w = 0, h = 0;
  std::vector<uint8_t> rgb;
  const uint8_t* at(int x, int y) const { return &rgb[(size_t(y) * size_t(w) + size_t(x)) * 3]; }
};
inline Png read_png(const std::filesystem::path& p) {
  Png out;
  int n = 0;
  unsigned char* px = stbi_load(p.string().c_str(), &out.w, &out.h, &n, 3);
  if (px) out.rgb.assign(px, px + size_t(out.w) * size_t(out.h) * 3);
  stbi_image_free(px);
  return out;
}

}  // namespace curvy::test

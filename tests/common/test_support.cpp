#include "test_support.hpp"

#include <atomic>
#include <fstream>
#include <sstream>
#include <ostream>
#include <cstdio>
#include <cstdlib>
#include <sys/wait.h>
#include <unistd.h>

namespace curvy::test {

namespace fs = std::filesystem;

fs::path shared_models_dir() {
  if (const char* env = std::getenv("CURVY_SHARED_MODELS")) return env;
  return CURVY_SHARED_MODELS_DIR;
}
fs::path shared_model(const std::string& file) { return shared_models_dir() / file; }
fs::path data_dir() { return CURVY_DATA_DIR; }
fs::path cli_path() { return CURVY_CLI_PATH; }

CliResult run_cli(const std::string& args, bool merge_stderr) {
  return run_command(cli_path().string() + " " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null"));
}

CliResult run_command(const std::string& cmd) {
  CliResult r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path temp_dir(const std::string& tag) {
  static std::atomic<int> counter{0};
  fs::path p = fs::temp_directory_path() /
               ("curvy-test-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void PrintTo(const ModelCase& m, std::ostream* os) {
  *os << m.file << " x" << m.scale << (m.up == UpAxis::Y ? " up y" : " up z");
}

std::string model_case_name(const ::testing::TestParamInfo<ModelCase>& info) {
  std::string n = info.param.file;
  for (auto& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

std::vector<ModelCase> shared_model_suite() {
  return {
      {"anchor.obj", 50, UpAxis::Z},        {"arc.stl", 1, UpAxis::Z},
      {"armadillo.obj", 70, UpAxis::Y},     {"bunny.obj", 40, UpAxis::Y},
      {"bunny_lowpoly.stl", 0.6, UpAxis::Z}, {"cactus.obj", 50, UpAxis::Y},
      {"castle.stl", 1, UpAxis::Z},         {"extruder_idler.obj", 1, UpAxis::Z},
      {"gazebo.stl", 1, UpAxis::Z},         {"hilbert_cube.stl", 15, UpAxis::Z},
      {"moai.stl", 6, UpAxis::Y},           {"mushroom.obj", 10, UpAxis::Y},
      {"pinion.obj", 30, UpAxis::Z},        {"spot.obj", 35, UpAxis::Y},
      {"teapot.stl", 30, UpAxis::Z},        {"u_overhang.obj", 1, UpAxis::Z},
      {"umbrella.stl", 1, UpAxis::Z},
  };
}

std::vector<ModelCase> small_model_suite() {
  return {
      {"anchor.obj", 50, UpAxis::Z},         {"arc.stl", 1, UpAxis::Z},
      {"bunny_lowpoly.stl", 0.6, UpAxis::Z}, {"cactus.obj", 50, UpAxis::Y},
      {"castle.stl", 1, UpAxis::Z},          {"extruder_idler.obj", 1, UpAxis::Z},
      {"gazebo.stl", 1, UpAxis::Z},          {"hilbert_cube.stl", 15, UpAxis::Z},
      {"pinion.obj", 30, UpAxis::Z},         {"spot.obj", 35, UpAxis::Y},
      {"u_overhang.obj", 1, UpAxis::Z},
  };
}

TriangleMesh make_box(double sx, double sy, double sz, Vec3d o) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back({o.x + ((i & 1) ? sx : 0), o.y + ((i & 2) ? sy : 0), o.z + ((i & 4) ? sz : 0)});
  // Each face as two triangles, counter-clockwise seen from outside.
  const uint32_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                            {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    m.faces.push_back({f[0], f[1], f[2]});
    m.faces.push_back({f[0], f[2], f[3]});
  }
  return m;
}

TriangleMesh make_sliver_roof_house(int n, int rows, double jitter_mm) {
  constexpr double kW = 60, kD = 40, kH = 30;
  TriangleMesh m;
  uint64_t state = 7;
  auto jitter = [&] {  // a small LCG: the same house on every platform
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return jitter_mm * (double(state >> 11) / double(1ull << 53) * 2 - 1);
  };
  const uint32_t un = uint32_t(n), per_level = 2 * (un + 1);
  // Level r: the south edge (y = 0) then the north edge (y = kD), x from 0 to kW.
  for (int r = 0; r <= rows; ++r)
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i <= n; ++i)
        m.vertices.push_back({kW * i / n, side * kD, kH * r / rows + (r == rows ? jitter() : 0.0)});
  auto s = [&](int r, uint32_t i) { return uint32_t(r) * per_level + i; };
  auto nn = [&](int r, uint32_t i) { return uint32_t(r) * per_level + un + 1 + i; };
  for (int r = 0; r < rows; ++r) {
    for (uint32_t i = 0; i < un; ++i) {
      m.faces.push_back({s(r, i), s(r, i + 1), s(r + 1, i + 1)});  // south wall, facing -y
      m.faces.push_back({s(r, i), s(r + 1, i + 1), s(r + 1, i)});
      m.faces.push_back({nn(r, i + 1), nn(r, i), nn(r + 1, i)});  // north wall, facing +y
      m.faces.push_back({nn(r, i + 1), nn(r + 1, i), nn(r + 1, i + 1)});
    }
    m.faces.push_back({nn(r, 0), s(r, 0), s(r + 1, 0)});  // west, facing -x
    m.faces.push_back({nn(r, 0), s(r + 1, 0), nn(r + 1, 0)});
    m.faces.push_back({s(r, un), nn(r, un), nn(r + 1, un)});  // east, facing +x
    m.faces.push_back({s(r, un), nn(r + 1, un), s(r + 1, un)});
  }
  for (uint32_t i = 0; i < un; ++i) {
    m.faces.push_back({s(rows, i), s(rows, i + 1), nn(rows, i + 1)});  // the roof, facing +z
    m.faces.push_back({s(rows, i), nn(rows, i + 1), nn(rows, i)});
    m.faces.push_back({s(0, i), nn(0, i + 1), s(0, i + 1)});  // the floor, facing -z
    m.faces.push_back({s(0, i), nn(0, i), nn(0, i + 1)});
  }
  return m;
}

TriangleMesh make_cylinder(double r, double h, int n, double cx, double cy) {
  TriangleMesh m;
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < n; ++i) {
      const double a = 2 * kPi * i / n;
      m.vertices.push_back({cx + r * std::cos(a), cy + r * std::sin(a), k * h});
    }
  const uint32_t bc = uint32_t(m.vertices.size());
  m.vertices.push_back({cx, cy, 0});
  m.vertices.push_back({cx, cy, h});
  const uint32_t un = uint32_t(n);
  for (uint32_t i = 0; i < un; ++i) {
    const uint32_t j = (i + 1) % un;
    m.faces.push_back({i, j, un + j});
    m.faces.push_back({i, un + j, un + i});
    m.faces.push_back({bc, j, i});
    m.faces.push_back({bc + 1, un + i, un + j});
  }
  return m;
}

TriangleMesh merge(const std::vector<TriangleMesh>& parts) {
  TriangleMesh m;
  for (const auto& p : parts) {
    const uint32_t base = uint32_t(m.vertices.size());
    m.vertices.insert(m.vertices.end(), p.vertices.begin(), p.vertices.end());
    for (const auto& f : p.faces) m.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
  }
  return m;
}

TriangleMesh make_t_shape() {
  // Post 10x10x20 centred under a 40x10x5 bar; the two touch at z = 20. As
  // separate closed shells the union is what a slicer sees.
  return merge({make_box(10, 10, 20, {15, 0, 0}), make_box(40, 10, 5, {0, 0, 20})});
}

void write_declared_size_zip(const std::filesystem::path& path, uint32_t declared) {
  const std::string name = "3D/3dmodel.model", data = "<model/>";
  std::string z;
  auto u16 = [&z](uint32_t v) { z += char(v & 0xff), z += char((v >> 8) & 0xff); };
  auto u32 = [&](uint32_t v) { u16(v & 0xffff), u16(v >> 16); };
  // local file header (stored, no CRC check reached), the data, the central directory, its end
  u32(0x04034b50), u16(20), u16(0), u16(0), u16(0), u16(0), u32(0), u32(uint32_t(data.size())), u32(declared);
  u16(uint32_t(name.size())), u16(0);
  z += name + data;
  const uint32_t cd_off = uint32_t(z.size());
  u32(0x02014b50), u16(20), u16(20), u16(0), u16(0), u16(0), u16(0), u32(0), u32(uint32_t(data.size())), u32(declared);
  u16(uint32_t(name.size())), u16(0), u16(0), u16(0), u16(0), u32(0), u32(0);
  z += name;
  const uint32_t cd_size = uint32_t(z.size()) - cd_off;
  u32(0x06054b50), u16(0), u16(0), u16(1), u16(1), u32(cd_size), u32(cd_off), u16(0);
  std::ofstream(path, std::ios::binary).write(z.data(), std::streamsize(z.size()));
}

}  // namespace curvy::test

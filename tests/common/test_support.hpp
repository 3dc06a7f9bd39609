#pragma once
// Test support: where the test models are, how to make each printable, and
// small constructed meshes with known answers.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "curvy/mesh/mesh.hpp"
#include "curvy/mesh/placement.hpp"

namespace curvy::test {

/// ../shared/models (override with the CURVY_SHARED_MODELS environment variable).
std::filesystem::path shared_models_dir();
/// One shared model's file: shared_models_dir() / file.
std::filesystem::path shared_model(const std::string& file);
/// The repository's data/ folder.
std::filesystem::path data_dir();
/// build/bin/curvy.
std::filesystem::path cli_path();
/// Exit code and output of one run of the curvy CLI.
struct CliResult {
  int code = -1;
  std::string out;  ///< stdout, and stderr too when merged
};
/// Runs a shell command line: exit code (-1 when it did not exit) and its stdout, as
/// the line itself redirects it.
CliResult run_command(const std::string& cmd);
/// Runs `curvy ARGS` through the shell; stderr joins stdout when merge_stderr.
CliResult run_cli(const std::string& args, bool merge_stderr = true);
/// The whole content of a file (binary), "" when it cannot be read.
std::string read_file(const std::filesystem::path& p);
/// A zip of one stored entry "3D/3dmodel.model" (a few bytes of data) whose headers
/// declare `declared` bytes uncompressed: what a 3MF zip bomb shows before it is inflated.
void write_declared_size_zip(const std::filesystem::path& path, uint32_t declared);
/// A fresh empty temporary folder, removed at process exit is not guaranteed.
std::filesystem::path temp_dir(const std::string& tag);

/// One shared model with the placement that makes it a printable size.
struct ModelCase {
  std::string file;   ///< name inside shared_models_dir()
  double scale = 1;
  UpAxis up = UpAxis::Z;
  std::filesystem::path path() const { return shared_models_dir() / file; }
};
/// Prints "bunny.obj x40 up y" instead of the bytes, in test names and failures.
void PrintTo(const ModelCase& m, std::ostream* os);
/// A gtest-safe name for a parameterised test over models ("bunny_obj").
std::string model_case_name(const ::testing::TestParamInfo<ModelCase>& info);
/// Every model in ../shared/models, scaled to 30..80 mm (SOURCES.md gives units and up axes).
std::vector<ModelCase> shared_model_suite();
/// The small ones (fewer than ~12k faces), for the slower end-to-end invariants.
std::vector<ModelCase> small_model_suite();

/// Axis-aligned box [x0,x0+sx] x [y0,y0+sy] x [z0,z0+sz], outward normals.
TriangleMesh make_box(double sx, double sy, double sz, Vec3d origin = {0, 0, 0});
/// Closed vertical cylinder of radius r and height h with n sides, axis through (cx, cy).
TriangleMesh make_cylinder(double r, double h, int n, double cx = 0, double cy = 0);
/// Concatenates meshes (no welding).
TriangleMesh merge(const std::vector<TriangleMesh>& parts);
/// A 60 x 40 x 30 mm house as a CAD export gives it: the walls a grid of n x rows quads, the
/// flat roof and floor each a strip of 2n triangles 60/n mm wide spanning the 40 mm depth,
/// the roof's corners up to `jitter_mm` off its plane (rounded coordinates), pseudo-random.
TriangleMesh make_sliver_roof_house(int n, int rows, double jitter_mm);
/// The T shape of the support issue: a 10x10x20 post with a 40x10x5 bar on top.
TriangleMesh make_t_shape();

}  // namespace curvy::test

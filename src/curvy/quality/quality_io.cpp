// Quality sources and storage (paper Sec. 3.2: Q is stored per vertex).
#include "curvy/quality/quality_io.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/saliency/saliency.hpp"
#include "curvy/settings/schema.hpp"

namespace curvy {

namespace fs = std::filesystem;

void save_quality_ply(const QualityField& field, const fs::path& path) {
  write_ply(field.mesh_with_quality(), path);
}

namespace {

/// Two positions are the same vertex when closer than this fraction of (bbox diagonal +
/// largest |coordinate|): a PLY stores float32 (about 6e-8 relative) and ASCII writers
/// often 6 significant digits (5e-7), while distinct vertices of a mesh lie orders of
/// magnitude further apart.
constexpr double kMatchRel = 1e-6;

std::string fmt_point(const Vec3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g, %g)", v.x, v.y, v.z);
  return buf;
}

/// Q vertex positions hashed into cells of edge >= tol, for nearest-within-tol queries.
class PointCells {
 public:
  PointCells(const std::vector<Vec3d>& pts, double tol) : pts_(pts), tol_(tol) {
    BBox3d box;
    for (const Vec3d& p : pts)
      if (is_finite(p)) box.add(p);
    cell_ = std::max(2 * tol, box.diagonal() / double(kAxisCells / 2));
    if (!(cell_ > 0)) cell_ = 1;  // every point at one place (a degenerate file): any cell will do
    origin_ = box.empty() ? Vec3d{} : box.min - Vec3d{cell_, cell_, cell_};
    for (uint32_t i = 0; i < pts.size(); ++i)
      if (is_finite(pts[i])) keys_.push_back({key(cell_of(pts[i])), i});
    std::sort(keys_.begin(), keys_.end());
  }
  /// Index of the nearest point within tol of p, or -1.
  int64_t nearest(const Vec3d& p) const {
    if (!is_finite(p)) return -1;
    const auto c = cell_of(p);
    int64_t best = -1;
    double best_d = tol_;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const std::array<int64_t, 3> n{c[0] + dx, c[1] + dy, c[2] + dz};
          if (!inside(n)) continue;
          const uint64_t k = key(n);
          auto it = std::lower_bound(keys_.begin(), keys_.end(), std::pair<uint64_t, uint32_t>{k, 0});
          for (; it != keys_.end() && it->first == k; ++it) {
            const double d = norm(pts_[it->second] - p);
            if (d <= best_d) {
              best_d = d;
              best = it->second;
            }
          }
        }
    return best;
  }

 private:
  static constexpr int64_t kAxisCells = int64_t(1) << 21;  // 3 x 21 bits fit one key
  std::array<int64_t, 3> cell_of(const Vec3d& p) const {
    std::array<int64_t, 3> c{};
    for (int a = 0; a < 3; ++a)
      c[size_t(a)] = int64_t(std::clamp(std::floor((p[a] - origin_[a]) / cell_), -1.0, double(kAxisCells)));
    return c;
  }
  static bool inside(const std::array<int64_t, 3>& c) {
    for (int64_t v : c)
      if (v < 0 || v >= kAxisCells) return false;
    return true;
  }
  static uint64_t key(const std::array<int64_t, 3>& c) {
    return (uint64_t(c[0]) << 42) | (uint64_t(c[1]) << 21) | uint64_t(c[2]);
  }
  const std::vector<Vec3d>& pts_;
  double tol_, cell_ = 1;
  Vec3d origin_;
  std::vector<std::pair<uint64_t, uint32_t>> keys_;
};

}  // namespace

std::vector<float> load_quality_for(const TriangleMesh& mesh, const fs::path& quality_file,
                                    std::vector<std::string>* notes) {
  MeshReadOptions ro;
  ro.notes = notes;
  const TriangleMesh q = load_mesh(quality_file, ro);
  const std::string where = quality_file.string() + ": ";
  const std::string what_to_do =
      "; a quality file holds the model's own vertices in the model file's coordinates (before model.scale, "
      "model.up and placement): write it from this model with 'curvy saliency MODEL -o Q.ply' or save it "
      "from the editor";
  if (q.quality.empty())
    throw Error(ErrorKind::BadInput,
                where + "no per-vertex 'quality' property; write one with 'curvy saliency' or the editor");
  if (q.quality.size() != mesh.vertices.size())
    throw Error(ErrorKind::BadInput, where + "has " + std::to_string(q.quality.size()) +
                                         " vertex qualities but the model has " +
                                         std::to_string(mesh.vertices.size()) + " vertices" + what_to_do);
  const size_t n = mesh.vertices.size();
  double max_abs = 0;
  for (const Vec3d& v : mesh.vertices)
    if (is_finite(v)) max_abs = std::max({max_abs, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  const double tol = kMatchRel * (mesh.bbox().diagonal() + max_abs);
  // Usually the file lists the vertices in the model's order (it was written from it).
  bool same_order = true;
  for (size_t i = 0; i < n && same_order; ++i) same_order = norm(q.vertices[i] - mesh.vertices[i]) <= tol;
  if (same_order) return q.quality;
  // Otherwise match each model vertex to the file's vertex at its position, one to one.
  const PointCells cells(q.vertices, tol);
  std::vector<float> out(n);
  std::vector<char> used(n, 0);
  size_t unmatched = 0, first = n;
  for (size_t i = 0; i < n; ++i) {
    const int64_t j = cells.nearest(mesh.vertices[i]);
    if (j < 0 || used[size_t(j)]) {
      if (unmatched++ == 0) first = i;
      continue;
    }
    used[size_t(j)] = 1;
    out[i] = q.quality[size_t(j)];
  }
  if (unmatched > 0) {
    char tol_text[32];
    std::snprintf(tol_text, sizeof tol_text, "%.3g", tol);
    throw Error(ErrorKind::BadInput, where + std::to_string(unmatched) + " of the model's " + std::to_string(n) +
                                         " vertices have no vertex of their own at the same position in the quality "
                                         "file (within " + tol_text + "), the first is vertex " +
                                         std::to_string(first) + " at " + fmt_point(mesh.vertices[first]) +
                                         "; the file was written for another mesh or for a moved or scaled copy" +
                                         what_to_do);
  }
  return out;
}

QualitySource resolve_quality(const TriangleMesh& mesh, const QualitySettings& s, const fs::path& quality_file) {
  const size_t n = mesh.vertices.size();
  const bool own = mesh.quality.size() == n && n > 0;
  if (s.source == QualitySourceKind::Uniform) return {std::vector<float>(n, float(s.uniform_value)), "uniform"};
  if (s.source == QualitySourceKind::Saliency) return {mesh_saliency(mesh), "saliency"};
  if (!quality_file.empty()) return {load_quality_for(mesh, quality_file), "file " + quality_file.string()};
  if (own) return {mesh.quality, "file"};
  if (s.source == QualitySourceKind::File)
    throw Error(ErrorKind::BadInput,
                "quality.source=file but the model has no per-vertex quality; pass a quality PLY "
                "(--quality) or use --set quality.source=saliency");
  return {mesh_saliency(mesh), "saliency"};
}

void save_project(const fs::path& path, const Project& p) {
  nlohmann::ordered_json j;
  j["format"] = "curvy-project";
  j["version"] = 1;
  fs::path model = p.model;
  std::error_code ec;
  const fs::path base = fs::absolute(path, ec).parent_path();
  if (!ec && model.is_absolute()) {
    const fs::path rel = fs::relative(model, base, ec);
    if (!ec && !rel.empty()) model = rel;
  }
  j["model"] = model.generic_string();
  j["quality"] = p.quality;
  if (p.mesh) {
    std::vector<double> xyz;
    xyz.reserve(3 * p.mesh->vertices.size());
    for (const Vec3d& v : p.mesh->vertices) xyz.insert(xyz.end(), {v.x, v.y, v.z});
    std::vector<uint32_t> idx;
    idx.reserve(3 * p.mesh->faces.size());
    for (const Face& f : p.mesh->faces) idx.insert(idx.end(), f.begin(), f.end());
    j["mesh"] = {{"vertices", xyz}, {"faces", idx}};
  }
  j["settings"] = nlohmann::json::parse(settings_to_json(p.settings));
  const std::string text = j.dump(1);
  write_file_atomically(path, [&](std::ostream& out) { out << text << '\n'; });
}

Project load_project(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::Io, path.string() + ": cannot open the project file");
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(ErrorKind::BadInput, path.string() + ": not valid JSON at byte " + std::to_string(e.byte) +
                                         "; a project file is written by the editor");
  }
  auto bad = [&](const std::string& what) {
    return Error(ErrorKind::BadInput, path.string() + ": " + what);
  };
  if (!j.is_object() || j.value("format", "") != "curvy-project") throw bad("not a Curvy project (no \"format\": \"curvy-project\")");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != 1)
    throw bad("unsupported project version (this Curvy reads version 1)");
  if (!j.contains("model") || !j["model"].is_string()) throw bad("\"model\" must be a file name string");
  Project p;
  p.model = fs::path(j["model"].get<std::string>());
  if (p.model.is_relative()) p.model = path.parent_path() / p.model;
  if (j.contains("quality")) {
    if (!j["quality"].is_array()) throw bad("\"quality\" must be an array of numbers");
    p.quality.reserve(j["quality"].size());
    for (size_t i = 0; i < j["quality"].size(); ++i) {
      const auto& v = j["quality"][i];
      if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0 || v.get<double>() > 1)
        throw bad("quality[" + std::to_string(i) + "] must be a number in [0, 1]");
      p.quality.push_back(v.get<float>());
    }
  }
  if (j.contains("mesh")) {
    const auto& m = j["mesh"];
    if (!m.is_object() || !m.contains("vertices") || !m["vertices"].is_array() || !m.contains("faces") ||
        !m["faces"].is_array() || m["vertices"].size() % 3 != 0 || m["faces"].size() % 3 != 0)
      throw bad("\"mesh\" must be {\"vertices\": [x, y, z, ...], \"faces\": [a, b, c, ...]}");
    TriangleMesh mesh;
    const auto& xyz = m["vertices"];
    for (size_t i = 0; i < xyz.size(); i += 3) {
      for (size_t k = 0; k < 3; ++k)
        if (!xyz[i + k].is_number() || !std::isfinite(xyz[i + k].get<double>()))
          throw bad("mesh.vertices[" + std::to_string(i + k) + "] must be a finite number");
      mesh.vertices.push_back({xyz[i].get<double>(), xyz[i + 1].get<double>(), xyz[i + 2].get<double>()});
    }
    const auto& fi = m["faces"];
    for (size_t i = 0; i < fi.size(); i += 3) {
      Face f{};
      for (size_t k = 0; k < 3; ++k) {
        if (!fi[i + k].is_number_unsigned() || fi[i + k].get<uint64_t>() >= mesh.vertices.size())
          throw bad("mesh.faces[" + std::to_string(i + k) + "] must be a vertex index below " +
                    std::to_string(mesh.vertices.size()));
        f[k] = fi[i + k].get<uint32_t>();
      }
      mesh.faces.push_back(f);
    }
    if (p.quality.size() != mesh.vertices.size())
      throw bad("\"quality\" has " + std::to_string(p.quality.size()) + " values but \"mesh\" has " +
                std::to_string(mesh.vertices.size()) + " vertices");
    p.mesh = std::move(mesh);
  }
  if (j.contains("settings")) apply_json_text(p.settings, j["settings"].dump(), path.string() + " (settings)");
  return p;
}

}  // namespace curvy

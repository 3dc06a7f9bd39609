// Quality sources and storage (paper Sec. 3.2: Q is stored per vertex).
#include "curvy/quality/quality_io.hpp"

#include <cmath>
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

std::vector<float> load_quality_for(const TriangleMesh& mesh, const fs::path& quality_file) {
  const TriangleMesh q = load_mesh(quality_file);
  if (q.quality.empty())
    throw Error(ErrorKind::BadInput, quality_file.string() +
                                         ": no per-vertex 'quality' property; write one with 'curvy saliency' or the editor");
  if (q.quality.size() != mesh.vertices.size())
    throw Error(ErrorKind::BadInput, quality_file.string() + ": has " + std::to_string(q.quality.size()) +
                                         " vertex qualities but the model has " +
                                         std::to_string(mesh.vertices.size()) +
                                         " vertices; use a quality file written for this model");
  return q.quality;
}

QualitySource resolve_quality(const TriangleMesh& mesh, const QualitySettings& s, const fs::path& quality_file) {
  const size_t n = mesh.vertices.size();
  const bool own = mesh.quality.size() == n && n > 0;
  if (s.source == "uniform") return {std::vector<float>(n, float(s.uniform_value)), "uniform"};
  if (s.source == "saliency") return {mesh_saliency(mesh), "saliency"};
  if (!quality_file.empty()) return {load_quality_for(mesh, quality_file), "file " + quality_file.string()};
  if (own) return {mesh.quality, "file"};
  if (s.source == "file")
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
  if (j.contains("settings")) apply_json_text(p.settings, j["settings"].dump(), path.string() + " (settings)");
  return p;
}

}  // namespace curvy

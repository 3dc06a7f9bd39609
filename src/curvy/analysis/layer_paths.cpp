#include "curvy/analysis/layer_paths.hpp"

#include <cctype>
#include <cmath>

#include "curvy/gcode/writer.hpp"

namespace curvy {

namespace {
/// Consecutive moves whose ends are closer than this (mm) are one path; a path whose
/// ends are this close is a loop.
constexpr double kJoinTolMm = 1e-3;
/// Moves shorter than this in XY (mm) are retractions or Z moves, not path segments.
constexpr double kMinSegmentMm = 1e-6;
constexpr double kDefaultFilamentMm = 1.75;

}  // namespace

double filament_diameter_of(const ParsedGcode& g, double given) {
  if (given > 0) return given;
  if (const std::string* v = find_comment_value(g, "filament_diameter")) {
    // PrusaSlicer writes one value per extruder, comma separated: take the first.
    try {
      const double d = std::stod(*v);
      if (d > 0.1 && d < 10) return d;
    } catch (const std::exception&) {
    }
  }
  return kDefaultFilamentMm;
}

namespace {

double layer_height(const ParsedGcode& g, size_t i) {
  if (i >= g.layer_z.size()) return 0.2;
  const double h = i == 0 ? g.layer_z[0] : g.layer_z[i] - g.layer_z[i - 1];
  return h > 1e-3 ? h : 0.2;
}
}  // namespace

PathRole classify_feature(const std::string& type) {
  if (type == "Support material" || type == "Support material interface") return PathRole::Support;
  if (type.empty() || type == "Skirt/Brim" || type == "Skirt" || type == "Brim" || type == "Wipe tower" ||
      type == "Custom" || type == "PRIME-TOWER")
    return PathRole::Other;
  return PathRole::Object;
}

ObjectPart classify_object_part(const std::string& type) {
  if (classify_feature(type) != PathRole::Object) return ObjectPart::Other;
  std::string t = type;
  for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (t.find("perimeter") != std::string::npos) return ObjectPart::Perimeter;
  if (t.find("infill") != std::string::npos) return ObjectPart::Infill;
  return ObjectPart::Other;
}

bool LayerPaths::has(PathRole r) const {
  for (const LayerPath& p : paths)
    if (p.role == r) return true;
  return false;
}

std::vector<LayerPaths> extract_layer_paths(const ParsedGcode& g, const LayerPathsOptions& opt) {
  std::vector<LayerPaths> layers(g.layer_z.size());
  for (size_t i = 0; i < layers.size(); ++i) {
    layers[i].layer = static_cast<int>(i);
    layers[i].z_mm = g.layer_z[i];
    layers[i].height_mm = layer_height(g, i);
  }
  const double d = filament_diameter_of(g, opt.filament_diameter_mm);
  const double fil_area = kPi * d * d / 4;
  bool open = false;  // the last path of the current layer can be extended
  int open_layer = -1;
  Vec2d last_end;
  for (const GcodeMove& m : g.moves) {
    if (m.layer < 0 || static_cast<size_t>(m.layer) >= layers.size()) continue;
    const double len = m.xy_length();
    if (!m.extrudes()) {
      if (len > kMinSegmentMm) open = false;  // travel breaks the path
      continue;
    }
    if (len <= kMinSegmentMm) continue;  // unretract, or a Z move that extrudes
    LayerPaths& L = layers[static_cast<size_t>(m.layer)];
    const Vec2d a{m.from.x, m.from.y}, b{m.to.x, m.to.y};
    const bool extend = open && open_layer == m.layer && !L.paths.empty() && L.paths.back().type == m.type &&
                        norm(a - last_end) < kJoinTolMm;
    if (!extend) {
      LayerPath p;
      p.type = m.type;
      p.role = classify_feature(m.type);
      p.first_segment = static_cast<uint32_t>(L.segments.size());
      L.paths.push_back(std::move(p));
    }
    LayerPath& p = L.paths.back();
    const double h = m.height_mm > 0 ? m.height_mm : L.height_mm;
    double w = m.width_mm;
    if (w <= 0) w = std::clamp(m.e * fil_area / (len * h), opt.min_width_mm, opt.max_width_mm);
    L.segments.push_back({a, b, w, static_cast<uint32_t>(L.paths.size() - 1)});
    ++p.segment_count;
    p.length_mm += len;
    p.filament_mm += m.e;
    open = true;
    open_layer = m.layer;
    last_end = b;
  }
  for (LayerPaths& L : layers)
    for (LayerPath& p : L.paths) {
      const Vec2d s = L.segments[p.first_segment].a;
      const Vec2d e = L.segments[p.first_segment + p.segment_count - 1].b;
      p.closed = p.segment_count > 2 && norm(s - e) < kJoinTolMm;
    }
  return layers;
}

void append_layer_paths(LayerPaths& layer, const std::vector<PathGroup>& groups, double filament_diameter_mm) {
  for (const PathGroup& g : groups)
    for (const ExtrusionPath& path : g.paths) {
      const size_t n = path.points.size();
      if (n < 2) continue;
      LayerPath p;
      p.type = std::string(role_name(path.role));
      p.role = classify_feature(p.type);
      p.first_segment = static_cast<uint32_t>(layer.segments.size());
      p.closed = path.closed && n > 2;
      const auto path_index = static_cast<uint32_t>(layer.paths.size());
      const size_t segments = p.closed ? n : n - 1;
      for (size_t k = 0; k < segments; ++k) {
        const Vec2d a = geo::to_vec(path.points[k]), b = geo::to_vec(path.points[(k + 1) % n]);
        const double len = norm(b - a);
        if (len <= kMinSegmentMm) continue;
        layer.segments.push_back({a, b, path.width_mm, path_index});
        ++p.segment_count;
        p.length_mm += len;
      }
      if (p.segment_count == 0) continue;
      p.filament_mm = p.length_mm * filament_per_mm(path.width_mm, path.height_mm, filament_diameter_mm);
      layer.paths.push_back(std::move(p));
    }
}

std::string detect_slicer(const ParsedGcode& g) {
  for (const std::string& c : g.header_comments) {
    if (c.find("Curvy") != std::string::npos) return "Curvy";
    if (c.find("PrusaSlicer") != std::string::npos) return "PrusaSlicer";
    if (c.find("Cura") != std::string::npos) return "CuraEngine";
  }
  if (find_comment_value(g, "support_material_spacing")) return "PrusaSlicer";
  return "unknown";
}

}  // namespace curvy

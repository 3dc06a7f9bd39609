#include "curvy/analysis/layer_paths.hpp"

#include <cctype>
#include <cmath>

#include "curvy/gcode/stats.hpp"
#include "curvy/gcode/writer.hpp"

namespace curvy {

namespace {
/// Consecutive moves whose ends are closer than this (mm) are one path; a path whose
/// ends are this close is a loop.
constexpr double kJoinTolMm = 1e-3;
/// Moves shorter than this in XY (mm) are retractions or Z moves, not path segments.
constexpr double kMinSegmentMm = 1e-6;
constexpr double kDefaultFilamentMm = 1.75;
/// LayerPathsBuilder::owner_ of a move that belongs to no path (yet), and of the moves
/// before path p (kTravelInto - p).
constexpr int64_t kTrailing = -1;
constexpr int64_t kTravelInto = -2;

}  // namespace

double filament_diameter_from(const std::string& file_value, double given) {
  if (given > 0) return given;
  if (!file_value.empty()) {
    // PrusaSlicer writes one value per extruder, comma separated: take the first.
    try {
      const double d = std::stod(file_value);
      if (d > 0.1 && d < 10) return d;
    } catch (const std::exception&) {
    }
  }
  return kDefaultFilamentMm;
}

double filament_diameter_of(const ParsedGcode& g, double given) {
  const std::string* v = find_comment_value(g, "filament_diameter");
  return filament_diameter_from(v ? *v : std::string(), given);
}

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

LayerPathsBuilder::LayerPathsBuilder(const LayerPathsOptions& opt, double filament_diameter_mm)
    : opt_(opt), fil_area_(kPi * filament_diameter_mm * filament_diameter_mm / 4), lim_(opt.limits) {}

void LayerPathsBuilder::command(const GcodeCommand& c) { apply_machine_limits(c, lim_); }

void LayerPathsBuilder::move(const GcodeMove& m) {
  if (m.layer < 0) return;
  timed_.push_back({m.to - m.from, m.e, m.feed_mm_s});
  owner_.push_back(kTrailing);
  const double len = m.xy_length();
  if (!m.extrudes()) {
    if (len > kMinSegmentMm) open_ = false;  // travel breaks the path
    pending_travel_mm_ += len;
    return;
  }
  if (len <= kMinSegmentMm) return;  // unretract, or a Z move that extrudes
  LayerPaths& L = cur_;
  const Vec2d a{m.from.x, m.from.y}, b{m.to.x, m.to.y};
  const bool extend = open_ && !L.paths.empty() && L.paths.back().type == m.type && norm(a - last_end_) < kJoinTolMm;
  if (!extend) {
    LayerPath p;
    p.type = m.type;
    p.role = classify_feature(m.type);
    p.first_segment = static_cast<uint32_t>(L.segments.size());
    p.travel_mm = pending_travel_mm_;
    p.after_travel = pending_travel_mm_ > kMinSegmentMm;
    L.paths.push_back(std::move(p));
  }
  // The moves since the last extrusion lead into this path (or continue it).
  const auto path_index = static_cast<int64_t>(L.paths.size() - 1);
  for (size_t k = pending_from_; k + 1 < owner_.size(); ++k) owner_[k] = extend ? path_index : kTravelInto - path_index;
  owner_.back() = path_index;
  pending_from_ = owner_.size();
  pending_travel_mm_ = 0;
  LayerPath& p = L.paths.back();
  // A width from E needs the layer height, known when the layer ends.
  if (m.width_mm <= 0) pending_.push_back({static_cast<uint32_t>(L.segments.size()), m.e, len, m.height_mm});
  L.segments.push_back({a, b, m.width_mm, static_cast<uint32_t>(L.paths.size() - 1)});
  ++p.segment_count;
  p.length_mm += len;
  p.filament_mm += m.e;
  open_ = true;
  last_end_ = b;
}

LayerPaths LayerPathsBuilder::end_layer(double z_mm) {
  LayerPaths L = std::move(cur_);
  cur_ = LayerPaths{};
  cur_.layer = L.layer + 1;
  L.z_mm = z_mm;
  const double h = L.layer == 0 ? z_mm : z_mm - prev_z_;
  L.height_mm = h > 1e-3 ? h : 0.2;
  prev_z_ = z_mm;
  for (const PendingWidth& w : pending_) {
    const double hh = w.move_height > 0 ? w.move_height : L.height_mm;
    L.segments[w.segment].width_mm = std::clamp(w.e * fil_area_ / (w.len * hh), opt_.min_width_mm, opt_.max_width_mm);
  }
  pending_.clear();
  const std::vector<double> t = estimate_move_times_s(timed_, lim_);
  for (size_t k = 0; k < t.size(); ++k) {
    L.time_s += t[k];
    if (owner_[k] >= 0) L.paths[size_t(owner_[k])].time_s += t[k];
    else if (owner_[k] <= kTravelInto) L.paths[size_t(kTravelInto - owner_[k])].travel_time_s += t[k];
  }
  timed_.clear();
  owner_.clear();
  pending_from_ = 0;
  for (LayerPath& p : L.paths) {
    const Vec2d s = L.segments[p.first_segment].a;
    const Vec2d e = L.segments[p.first_segment + p.segment_count - 1].b;
    p.closed = p.segment_count > 2 && norm(s - e) < kJoinTolMm;
  }
  open_ = false;  // a path never continues into the next layer
  return L;
}

std::vector<LayerPaths> extract_layer_paths(const ParsedGcode& g, const LayerPathsOptions& opt) {
  std::vector<LayerPaths> layers;
  layers.reserve(g.layer_z.size());
  LayerPathsOptions o = opt;
  o.limits = machine_limits_of(g, opt.limits);  // a parsed file's limits, wherever they stand
  LayerPathsBuilder b(o, filament_diameter_of(g, opt.filament_diameter_mm));
  // Parsed moves come layer by layer; hand-made ones may not: then by layer, stably.
  std::vector<size_t> order(g.moves.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return g.moves[x].layer < g.moves[y].layer; });
  size_t k = 0;
  for (size_t l = 0; l < g.layer_z.size(); ++l) {
    while (k < order.size() && g.moves[order[k]].layer < static_cast<int>(l)) ++k;  // layer -1
    for (; k < order.size() && g.moves[order[k]].layer == static_cast<int>(l); ++k) b.move(g.moves[order[k]]);
    layers.push_back(b.end_layer(g.layer_z[l]));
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

void SlicerDetector::header_comment(std::string_view c) {
  if (!found_.empty()) return;
  if (c.find("Curvy") != std::string_view::npos) found_ = "Curvy";
  else if (c.find("PrusaSlicer") != std::string_view::npos) found_ = "PrusaSlicer";
  else if (c.find("Cura") != std::string_view::npos) found_ = "CuraEngine";
}

void SlicerDetector::key(std::string_view key) {
  if (key == "support_material_spacing") prusa_key_ = true;
}

std::string SlicerDetector::name() const {
  if (!found_.empty()) return found_;
  return prusa_key_ ? "PrusaSlicer" : "unknown";
}

std::string detect_slicer(const ParsedGcode& g) {
  SlicerDetector d;
  for (const std::string& c : g.header_comments) d.header_comment(c);
  for (const auto& kv : g.key_values) d.key(kv.first);
  return d.name();
}

}  // namespace curvy

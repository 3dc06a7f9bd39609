#include "curvy/inject/inject.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "curvy/inject/replace.hpp"
#include "curvy/inject/support_block.hpp"
#include "curvy/inject/totals.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/pipeline/session.hpp"
#include "curvy/quality/quality_io.hpp"
#include "curvy/slicing/slicer.hpp"
#include "curvy/support/support_regions.hpp"

namespace curvy {

namespace {

/// A plain positive number from their config ("0.4"; not "100%", not "0" for auto).
bool config_value(const TheirGcode& g, const char* key, double& v) {
  const auto it = g.config.find(key);
  if (it == g.config.end()) return false;
  const std::string& s = it->second;
  if (s.empty() || s.find('%') != std::string::npos) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);  // "1500,1250": the first value
  return end != s.c_str() && std::isfinite(v) && v > 0;
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

/// The layers that print anything (a layer of their support only, taken out by --replace,
/// prints nothing and is no object layer).
std::vector<size_t> printed_layers(const TheirGcode& g) {
  std::vector<size_t> keep;
  for (const TheirLayer& l : g.layers)
    if (l.extrudes) keep.push_back(l.index);
  return keep;
}

/// Those layers as the slicer's layers: the same Z and heights, the outline as the slice.
std::vector<SliceLayer> their_slices(const TheirGcode& g, const std::vector<size_t>& keep) {
  std::vector<SliceLayer> out;
  out.reserve(keep.size());
  for (size_t k = 0; k < keep.size(); ++k) {
    const TheirLayer& l = g.layers[keep[k]];
    SliceLayer s;
    s.index = k;
    s.print_z = l.print_z;
    s.bottom_z = l.print_z - l.height_mm;
    s.slice_z = 0.5 * (s.bottom_z + s.print_z);
    s.regions = l.outline;
    out.push_back(std::move(s));
  }
  return out;
}

/// The object's extent in bed coordinates from the outlines (z: 0 to the top layer).
BBox3d outline_box(const TheirGcode& g) {
  BBox3d b;
  for (const TheirLayer& l : g.layers) {
    if (l.outline.empty()) continue;
    const geo::BBox2 e = geo::bbox(l.outline);
    b.add({geo::unscaled(e.min_x), geo::unscaled(e.min_y), 0});
    b.add({geo::unscaled(e.max_x), geo::unscaled(e.max_y), l.print_z});
  }
  return b;
}

/// The mesh and Q the curvy density reads (Sec. 3.4, Q^i and D^i): a quality file, a
/// model's own Q or saliency, or (neither) one triangle of uniform Q, which makes D ≡ Q.
struct QualityMesh {
  TriangleMesh mesh;
  std::vector<float> q;
  std::string source;
};

QualityMesh quality_mesh(const TheirGcode& g, const Settings& s, const InjectInput& in, InjectReport& rep) {
  QualityMesh m;
  if (in.quality.empty() && in.model.empty() && !in.mesh) {
    m.mesh.vertices = {{0, 0, -1}, {1, 0, -1}, {0, 1, -1}};
    m.mesh.faces = {{0, 1, 2}};
    m.q.assign(3, float(s.quality.uniform_value));
    m.source = "uniform";
    return m;
  }
  const bool file = !in.quality.empty();
  const std::filesystem::path path = in.mesh ? std::filesystem::path(in.mesh_name) : file ? in.quality : in.model;
  m.mesh = in.mesh ? *in.mesh : load_mesh(path);
  if (in.mesh && m.mesh.quality.size() != m.mesh.vertices.size())
    throw Error(ErrorKind::Internal, "inject: " + in.mesh_name + " has " + std::to_string(m.mesh.quality.size()) +
                                         " quality values for " + std::to_string(m.mesh.vertices.size()) + " vertices");
  if (file && m.mesh.quality.size() != m.mesh.vertices.size())
    throw Error(ErrorKind::BadInput, "'" + path.string() + "' has no per-vertex quality; give a PLY with a "
                                     "`quality` property (from `curvy saliency` or the Studio), or use --model");
  // Bed coordinates are expected (their plate export); a mesh elsewhere is moved onto the
  // object their G-code prints: XY centres matched, bottom at z = 0.
  const BBox3d want = outline_box(g), have = m.mesh.bbox();
  const Vec3d shift{0.5 * (want.min.x + want.max.x) - 0.5 * (have.min.x + have.max.x),
                    0.5 * (want.min.y + want.max.y) - 0.5 * (have.min.y + have.max.y), -have.min.z};
  if (std::abs(shift.x) > 0.5 || std::abs(shift.y) > 0.5 || std::abs(shift.z) > 0.05) {
    for (Vec3d& v : m.mesh.vertices) v = v + shift;
    char msg[300];
    std::snprintf(msg, sizeof msg, "quality: %s is not in bed coordinates; moved by (%.2f, %.2f, %.2f) mm onto the "
                  "object of the G-code", path.string().c_str(), shift.x, shift.y, shift.z);
    rep.messages.push_back(msg);
  }
  const Vec3d ws = want.size(), hs = m.mesh.bbox().size();
  if (std::abs(ws.x - hs.x) > 0.05 * ws.x + 1 || std::abs(ws.z - hs.z) > 0.05 * ws.z + 1)
    rep.messages.push_back("quality: " + path.string() + " is " + num(hs.x) + " x " + num(hs.y) + " x " + num(hs.z) +
                           " mm, the G-code's object " + num(ws.x) + " x " + num(ws.y) + " x " + num(ws.z) +
                           " mm; is it the same model at the same scale?");
  if (!m.mesh.quality.empty() && m.mesh.quality.size() == m.mesh.vertices.size()) {
    m.q = m.mesh.quality;
    m.source = in.mesh ? in.mesh_name : "file " + path.string();
  } else {
    QualitySettings qs = s.quality;
    qs.source = QualitySourceKind::Saliency;
    m.q = resolve_quality(m.mesh, qs).values;
    m.source = "saliency of " + path.string();
  }
  return m;
}

BlockOptions block_options(const TheirGcode& g, const Settings& s) {
  const GcodeOptions go = gcode_options(s);
  BlockOptions b;
  b.filament_diameter_mm = go.filament_diameter_mm;
  b.extrusion_multiplier = go.extrusion_multiplier;
  b.travel_speed_mm_s = go.travel_speed_mm_s;
  b.first_layer_travel_speed_mm_s = go.first_layer_travel_speed_mm_s;
  b.retract_length_mm = go.retract_length_mm;
  b.retract_speed_mm_s = go.retract_speed_mm_s;
  b.retract_min_travel_mm = go.retract_min_travel_mm;
  b.z_hop_mm = go.z_hop_mm;
  b.z_speed_mm_s = go.z_speed_mm_s;
  b.firmware_retraction = g.firmware_retraction;
  switch (g.slicer) {
    case TheirSlicer::Cura:
      b.feature_comment = ";TYPE:SUPPORT";
      b.width_comments = false;
      break;
    case TheirSlicer::OrcaSlicer:
    case TheirSlicer::BambuStudio:
      b.feature_comment = "; FEATURE: Support";
      b.width_comments = false;
      break;
    default: break;
  }
  return b;
}

}  // namespace

std::vector<std::string> their_settings(const TheirGcode& g) {
  std::vector<std::string> o;
  double v = 0;
  auto set = [&](const char* key, double value) { o.push_back(std::string(key) + "=" + num(value)); };
  auto map = [&](const char* theirs, const char* ours) {
    if (config_value(g, theirs, v)) set(ours, v);
  };
  if (config_value(g, "support_material_extrusion_width", v) || config_value(g, "extrusion_width", v))
    set("support.width", v);
  map("support_material_speed", "support.speed");
  map("support_material_interface_speed", "support.interface_speed");
  map("filament_diameter", "printer.filament_diameter");
  map("extrusion_multiplier", "filament.extrusion_multiplier");
  map("travel_speed", "print.travel_speed");
  map("first_layer_speed", "print.first_layer_speed");
  map("extrusion_width", "print.extrusion_width");
  map("perimeters", "print.perimeters");
  map("filament_density", "filament.density");
  auto it = g.config.find("retract_length");
  if (it != g.config.end()) {
    const double r = std::strtod(it->second.c_str(), nullptr);
    if (std::isfinite(r) && r >= 0) set("print.retract_length", r);
  }
  map("retract_speed", "print.retract_speed");
  map("retract_before_travel", "print.retract_before_travel");
  it = g.config.find("retract_lift");
  if (it != g.config.end()) {
    const double r = std::strtod(it->second.c_str(), nullptr);
    if (std::isfinite(r) && r >= 0) set("print.z_hop", r);
  }
  // Their layer heights: the first and the most common other one.
  if (!g.layers.empty()) set("print.first_layer_height", g.layers.front().height_mm);
  if (g.layers.size() > 1) {
    std::vector<double> h;
    for (size_t i = 1; i < g.layers.size(); ++i) h.push_back(std::round(g.layers[i].height_mm * 1000) / 1000);
    std::sort(h.begin(), h.end());
    double best = h.front();
    size_t run = 0, best_run = 0;
    for (size_t i = 0; i < h.size(); ++i) {
      run = i > 0 && h[i] == h[i - 1] ? run + 1 : 1;
      if (run > best_run) best_run = run, best = h[i];
    }
    set("print.layer_height", best);
  }
  set("print.external_perimeter_width", g.external_width_mm);
  return o;
}

InjectReport inject_support(const TheirGcode& g, const Settings& settings_in, const InjectInput& in, std::string& out,
                            const Progress& progress) {
  InjectReport rep;
  rep.slicer = g.slicer;
  rep.layers = g.layers.size();
  Settings s = settings_in;
  if (s.support.mode == SupportMode::None) s.support.mode = SupportMode::Curvy;
  rep.has_curvy = s.support.mode == SupportMode::Curvy;

  // The support regions of their layers: the same algorithm as `curvy slice` (Sec. 3.4).
  const std::vector<size_t> keep = printed_layers(g);
  SupportResult regions;
  {
    ScopedStage t(rep.timings, "support_regions");
    regions = generate_support_regions(their_slices(g, keep), support_options(s), progress);
  }
  QualityMesh qm;
  {
    ScopedStage t(rep.timings, "quality");
    qm = quality_mesh(g, s, in, rep);
    rep.quality_source = qm.source;
  }
  std::vector<LayerToolpaths> object;
  object.reserve(keep.size());
  for (size_t k = 0; k < keep.size(); ++k) {
    object.push_back(g.layers[keep[k]].object);
    object.back().index = k;
  }
  SupportPaths paths = make_support_paths(object, regions, qm.mesh, qm.q, s, progress);
  for (const auto& st : paths.timings.stages) rep.timings.stages.push_back(st);
  rep.curvy = std::move(paths.curvy);

  // The blocks, then the file with them spliced in and its totals updated.
  ScopedStage t(rep.timings, "splice");
  const BlockOptions bo = block_options(g, s);
  const GcodeOptions go = gcode_options(s);
  KinematicLimits lim{go.max_accel_mm_s2, go.max_jerk_mm_s};
  lim.max_feedrate_mm_s = go.max_feedrate_mm_s;
  std::vector<InsertedBlock> blocks;
  for (size_t k = 0; k < keep.size(); ++k) {
    const TheirLayer& l = g.layers[keep[k]];
    if (k >= paths.groups.size() || !paths.groups[k] || paths.groups[k]->empty()) continue;
    InsertedBlock b;
    b.line = l.insert_line;
    const BlockResult r = write_support_block(b.text, l, k == 0, *paths.groups[k], bo, lim);
    if (r.paths == 0) continue;
    b.filament_mm = r.filament_mm;
    b.time_s = r.time_s;
    rep.support_paths += r.paths;
    rep.support_filament_mm += r.filament_mm;
    rep.support_time_s += r.time_s;
    ++rep.support_layers;
    blocks.push_back(std::move(b));
  }
  TotalsUpdate tu;
  tu.filament_diameter_mm = go.filament_diameter_mm;
  tu.filament_density_g_cm3 = go.filament_density_g_cm3;
  rep.their_time_s = their_print_time_s(g);
  splice_blocks(g, blocks, tu, out);
  return rep;
}

std::string strip_injected(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  bool inside = false;
  const size_t nb = std::strlen(kInjectBegin), ne = std::strlen(kInjectEnd);
  for (size_t a = 0; a < text.size();) {
    const size_t nl = text.find('\n', a);
    const size_t b = nl == std::string_view::npos ? text.size() : nl + 1;
    const std::string_view l = text.substr(a, b - a);
    if (!inside && l.substr(0, nb) == kInjectBegin) inside = true;
    else if (inside && l.substr(0, ne) == kInjectEnd) inside = false;
    else if (!inside) out += l;
    a = b;
  }
  return out;
}

InjectReport inject_gcode_file(const std::filesystem::path& theirs, const std::filesystem::path& out, bool replace,
                               const std::function<Settings(const TheirGcode&)>& settings_for,
                               const InjectInput& in, const Progress& progress) {
  progress("read", 0);
  StageTimings read_t;
  size_t removed = 0;
  const TheirGcode g = [&] {
    ScopedStage t(read_t, "read");
    std::string text = read_gcode_file_text(theirs);
    if (replace) {
      RemovedSupport rs = remove_their_support(text, theirs.string());
      removed = rs.sections;
      text = std::move(rs.text);
    }
    return read_their_gcode(std::move(text), theirs.string());
  }();
  progress("read", 1);
  std::string text;
  InjectReport r = inject_support(g, settings_for(g), in, text, progress);
  r.removed_sections = removed;
  r.timings.stages.insert(r.timings.stages.begin(), read_t.stages.begin(), read_t.stages.end());
  write_file_atomically(out, [&](std::ostream& o) { o.write(text.data(), std::streamsize(text.size())); });
  return r;
}

}  // namespace curvy

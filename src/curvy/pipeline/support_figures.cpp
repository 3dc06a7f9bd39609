#include "curvy/pipeline/support_figures.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <streambuf>

#include "curvy/core/parallel.hpp"
#include "curvy/mesh/raycast.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/toolpath/zigzag.hpp"

namespace curvy {

namespace {

bool is_support(ExtrusionRole r) {
  return r == ExtrusionRole::SupportMaterial || r == ExtrusionRole::SupportMaterialInterface;
}

}  // namespace

SupportContact support_contact(const SupportResult& regions,
                               const std::vector<std::shared_ptr<const std::vector<PathGroup>>>& groups,
                               const TriangleMesh& mesh, const std::vector<float>& quality,
                               const SupportContactOptions& opt) {
  const RayCaster caster(mesh);
  const bool has_q = quality.size() == mesh.vertices.size();
  const size_t n = std::min(regions.layers.size(), groups.size());
  std::vector<SupportContact> per(n);
  parallel_for_layers(n, {}, "support_contact", 0, 1, [&](size_t i) {
    if (!groups[i]) return;
    const SupportLayer& L = regions.layers[i];
    SupportContact& c = per[i];
    // Centrelines by bead width (a layer has one or two: base and interface).
    std::map<long, geo::Paths> by_width;
    for (const PathGroup& g : *groups[i])
      for (const ExtrusionPath& p : g.paths) {
        if (!is_support(p.role) || p.points.size() < 2) continue;
        c.support_length_mm += p.length_mm();
        geo::Path line = p.points;
        if (p.closed) line.push_back(p.points.front());
        by_width[std::lround(p.width_mm * 1000)].push_back(std::move(line));
      }
    if (L.E.empty()) return;
    // The surface this layer carries lies between its top and the top of T^{i+1}.
    const size_t j = i + 1 + size_t(std::max(0, regions.top_gap_layers));
    const double z = L.print_z;
    const double reach = (j < regions.layers.size() ? regions.layers[j].print_z
                                                    : z + double(regions.top_gap_layers + 1) * L.height_mm) -
                         z + 1e-3;
    for (const auto& [width_um, lines] : by_width) {
      const double w = double(width_um) / 1000;
      for (const geo::Path& piece : geo::intersection_polylines(lines, L.E)) {
        for (size_t k = 0; k + 1 < piece.size(); ++k) {
          const Vec2d a = geo::to_vec(piece[k]), b = geo::to_vec(piece[k + 1]);
          const double len = norm(b - a);
          if (len <= 0) continue;
          c.contact_length_mm += len;
          c.contact_area_mm2 += len * w;
          if (!has_q) continue;
          const int samples = std::max(1, int(std::ceil(len / opt.sample_mm)));
          for (int s = 0; s < samples; ++s) {
            const Vec2d p = a + (b - a) * ((s + 0.5) / samples);
            const auto hit = caster.cast({p.x, p.y, z}, {0, 0, 1}, reach);
            if (!hit) continue;
            const Face& f = mesh.faces[hit->face];
            const double q = quality[f[0]] * (1 - hit->u - hit->v) + quality[f[1]] * hit->u + quality[f[2]] * hit->v;
            if (q > opt.q_threshold) c.high_q_area_mm2 += len / samples * w;
          }
        }
      }
    }
    c.contact_layers = c.contact_length_mm > 0 ? 1 : 0;
  });
  SupportContact total;
  for (const SupportContact& c : per) {
    total.support_length_mm += c.support_length_mm;
    total.contact_length_mm += c.contact_length_mm;
    total.contact_area_mm2 += c.contact_area_mm2;
    total.high_q_area_mm2 += c.high_q_area_mm2;
    total.contact_layers += c.contact_layers;
  }
  return total;
}

SupportPathFigures support_path_figures(const std::vector<std::shared_ptr<const std::vector<PathGroup>>>& groups,
                                        double short_mm) {
  SupportPathFigures f;
  for (const auto& layer : groups) {
    if (!layer || layer->empty()) continue;
    ++f.layers;
    for (const PathGroup& g : *layer)
      for (const ExtrusionPath& p : g.paths) {
        const double len = p.length_mm();
        ++f.paths;
        f.length_mm += len;
        if (len < short_mm) {
          ++f.short_paths;
          f.short_length_mm += len;
        }
      }
  }
  return f;
}

PrintFigures print_figures(const GcodeStats& stats, const GcodeOptions& gcode) {
  PrintFigures f;
  // g = mm of filament × its cross-section (mm²) × density (g/cm³) / 1000.
  const double g_per_mm = std::numbers::pi * gcode.filament_diameter_mm * gcode.filament_diameter_mm / 4 *
                          gcode.filament_density_g_cm3 / 1000;
  // The support's part of a per-type figure: "Support material" and its interface.
  auto support_sum = [](const std::map<std::string, double>& by_type) {
    double sum = 0;
    for (const auto& [type, v] : by_type)
      if (type == role_name(ExtrusionRole::SupportMaterial) || type == role_name(ExtrusionRole::SupportMaterialInterface))
        sum += v;
    return sum;
  };
  f.support_filament_mm = support_sum(stats.filament_mm_by_type);
  f.support_filament_g = f.support_filament_mm * g_per_mm;
  f.total_filament_mm = stats.filament_mm;
  f.total_filament_g = stats.filament_g;
  f.print_time_s = stats.print_time_s;
  f.support_time_s = support_sum(stats.time_s_by_type);
  return f;
}

ZigzagBaseline zigzag_baseline(const Settings& settings, const ObjectPaths& object, const SupportRegions& regions,
                               const Progress& progress) {
  auto paths = std::make_shared<SupportPaths>();
  paths->mode = SupportMode::Zigzag;
  paths->groups.resize(object.layers.size());
  {
    ScopedStage t(paths->timings, "support_pattern");
    auto groups = zigzag_support(regions.support, zigzag_options(settings), progress);
    for (size_t i = 0; i < groups.size() && i < paths->groups.size(); ++i)
      if (!groups[i].empty()) paths->groups[i] = std::make_shared<const std::vector<PathGroup>>(std::move(groups[i]));
  }
  Settings s = settings;
  s.support.mode = SupportMode::Zigzag;
  progress.check();
  ZigzagBaseline b;
  std::string text;  // only its stats are kept
  b.stats = write_session_gcode(text, object, *paths, s);
  b.paths = std::move(paths);
  return b;
}

}  // namespace curvy

// Text and JSON forms of the support analysis.
#include <cstdio>
#include <istream>
#include <nlohmann/json.hpp>
#include <ostream>

#include "curvy/analysis/support_analysis.hpp"

namespace curvy {

namespace {
using nlohmann::json;

/// Rounds to 1e-4 so the JSON stays readable; the figures are not more precise than that.
double r4(double v) { return std::round(v * 1e4) / 1e4; }

json summary_json(const LengthSummary& s) {
  return {{"count", s.count}, {"total_mm", r4(s.total)}, {"mean_mm", r4(s.mean)}, {"min_mm", r4(s.min)},
          {"p5_mm", r4(s.p5)},  {"p50_mm", r4(s.p50)},     {"p95_mm", r4(s.p95)},   {"max_mm", r4(s.max)}};
}

json figures_json(const SupportLayerFigures& f, double bin_deg) {
  json j;
  if (f.layer >= 0) {
    j["layer"] = f.layer;
    j["z_mm"] = r4(f.z_mm);
    j["carried_by"] = f.carried_by;
  }
  j["support"] = {{"length_mm", r4(f.support_length_mm)},
                  {"filament_mm", r4(f.support_filament_mm)},
                  {"interface_length_mm", r4(f.interface_length_mm)},
                  {"paths", f.support_paths},
                  {"short_paths", f.short_support_paths},
                  {"short_length_mm", r4(f.short_support_length_mm)},
                  {"travels", f.support_travels},
                  {"travel_mm", r4(f.support_travel_mm)},
                  {"time_s", r4(f.support_time_s)},
                  {"travel_time_s", r4(f.support_travel_time_s)},
                  {"corners", f.support_corners},
                  {"turning_deg", r4(f.support_turning_deg)}};
  j["time_s"] = r4(f.time_s);
  j["object_length_mm"] = r4(f.object_length_mm);
  j["inside_object"] = {{"length_mm", r4(f.inside_object_mm)},
                        {"fraction", f.support_length_mm > 0 ? r4(f.inside_object_mm / f.support_length_mm) : 0.0}};
  json spans = summary_json(f.spans.spans);
  spans["over_d_max"] = f.spans.over_d_max;
  spans["over_d_max_fraction"] = r4(f.spans.over_d_max_fraction);
  spans["over_d_max_length_mm"] = r4(f.spans.over_d_max_length_mm);
  spans["contact_length_mm"] = r4(f.spans.contact_length_mm);
  for (const auto& [name, u] : {std::pair{"perimeter", &f.spans.perimeter}, std::pair{"infill", &f.spans.infill}}) {
    const std::string n = name;
    spans[n + "_over_support_length_mm"] = r4(u->over_support_mm);
    spans[n + "_unsupported_length_mm"] = r4(u->unsupported_mm);
    spans[n + "_unsupported_fraction_by_length"] = r4(u->fraction);
  }
  j["spans"] = std::move(spans);
  auto angles_json = [&](const AngleFigures& a) {
    return json{{"count", a.count},
                {"mean_deg", r4(a.mean_deg)},
                {"at_least_30_deg_fraction", r4(a.at_least_30_fraction)},
                {"bin_deg", bin_deg},
                {"histogram", a.histogram}};
  };
  j["crossing_angles"] = angles_json(f.angles);
  j["crossing_angles_perimeter"] = angles_json(f.angles_perimeter);
  j["crossing_angles_infill"] = angles_json(f.angles_infill);
  j["spacing"] = summary_json(f.spacing);
  j["widest_gap_mm"] = r4(f.widest_gap_mm);
  if (f.widest_gap_layer >= 0)
    j["widest_gap_at"] = {{"layer", f.widest_gap_layer}, {"x", r4(f.widest_gap_at.x)}, {"y", r4(f.widest_gap_at.y)}};
  return j;
}

/// The document without its rows (per_layer empty).
json document_json(const SupportAnalysis& a) {
  const SupportAnalysisOptions& o = a.options;
  json j;
  j["schema"] = "curvy.support_analysis/1";
  j["source"] = a.source;
  j["slicer"] = a.slicer;
  j["options"] = {{"d_max_mm", o.d_max_mm},
                  {"inside_tolerance_mm", o.inside_tolerance_mm},
                  {"contact_overlap_mm", o.contact_overlap_mm},
                  {"carry_window_mm", o.carry_window_mm},
                  {"spacing_step_mm", o.spacing_step_mm},
                  {"spacing_max_mm", o.spacing_max_mm},
                  {"angle_bin_deg", o.angle_bin_deg},
                  {"short_path_mm", o.short_path_mm}};
  j["layers"] = a.layers;
  j["support_layers"] = a.support_layers;
  j["object_filament_mm"] = r4(a.object_filament_mm);
  j["support_volume_mm3"] = r4(a.support_volume_mm3);
  j["total"] = figures_json(a.total, o.angle_bin_deg);
  const SupportFragmentation fr = support_fragmentation(a);
  j["support_paths_per_layer"] = r4(fr.paths_per_layer);
  j["support_mean_path_mm"] = r4(fr.mean_path_mm);
  j["support_short_length_fraction"] = r4(fr.short_length_fraction);
  j["support_time_fraction"] = r4(fr.time_fraction);
  j["support_corners_per_mm"] = r4(fr.corners_per_mm);
  j["support_turning_deg_per_mm"] = r4(fr.turning_deg_per_mm);
  j["per_layer"] = json::array();
  return j;
}

}  // namespace

SupportFragmentation support_fragmentation(const SupportAnalysis& a) {
  const SupportLayerFigures& t = a.total;
  SupportFragmentation f;
  if (a.support_layers > 0) f.paths_per_layer = double(t.support_paths) / double(a.support_layers);
  if (t.support_paths > 0) f.mean_path_mm = t.support_length_mm / double(t.support_paths);
  if (t.support_length_mm > 0) f.short_length_fraction = t.short_support_length_mm / t.support_length_mm;
  if (t.time_s > 0) f.time_fraction = (t.support_time_s + t.support_travel_time_s) / t.time_s;
  if (t.support_length_mm > 0) {
    f.corners_per_mm = double(t.support_corners) / t.support_length_mm;
    f.turning_deg_per_mm = t.support_turning_deg / t.support_length_mm;
  }
  return f;
}

namespace {
const char* const kTableRowHeader = "%6s %8s %9s %6s %8s %6s %6s %7s %7s %6s %6s %6s %6s %6s\n";
}  // namespace

std::string support_analysis_json(const SupportAnalysis& a, int indent) {
  json j = document_json(a);
  for (const auto& f : a.per_layer) j["per_layer"].push_back(figures_json(f, a.options.angle_bin_deg));
  return j.dump(indent);
}

std::string support_layer_json(const SupportLayerFigures& f, const SupportAnalysisOptions& o) {
  std::string text = figures_json(f, o.angle_bin_deg).dump(2);
  // As a row of the document's per_layer array: every line 4 further in.
  std::string out = "    ";
  for (char c : text) {
    out += c;
    if (c == '\n') out += "    ";
  }
  return out;
}

void write_support_analysis_json(std::ostream& out, const SupportAnalysis& a, std::istream& rows) {
  const std::string doc = document_json(a).dump(2);
  const std::string empty = "\"per_layer\": []";
  const size_t at = doc.find(empty);
  out << doc.substr(0, at) << "\"per_layer\": [";
  std::string line;
  bool first = true;
  while (std::getline(rows, line, '\0')) {  // rows are separated by NUL
    out << (first ? "\n" : ",\n") << line;
    first = false;
  }
  out << (first ? "]" : "\n  ]") << doc.substr(at + empty.size()) << "\n";
}

std::string support_layer_table_row(const SupportLayerFigures& f) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%6d %8.3f %9.1f %6zu %8.2f %6d %6zu %7.2f %7.2f %5.0f%% %6.1f %6.2f %5.0f%% %5.0f%%\n",
                f.layer, f.z_mm, f.support_length_mm, f.support_paths, f.inside_object_mm,
                f.carried_by.empty() ? -1 : f.carried_by.front(), f.spans.spans.count, f.spans.spans.max,
                f.spans.spans.p95, 100 * f.spans.over_d_max_fraction, f.angles.mean_deg, f.spacing.mean,
                100 * f.spans.perimeter.fraction, 100 * f.spans.infill.fraction);
  return buf;
}

std::string support_layer_table_header() {
  char buf[256];
  std::snprintf(buf, sizeof buf, kTableRowHeader, "layer", "z", "support", "paths", "inside", "below", "spans", "max",
                "p95", ">dmax", "angle", "space", "perim", "infill");
  return buf;
}

std::string support_analysis_table(const SupportAnalysis& a, bool per_layer) {
  std::string out;
  char buf[512];
  auto add = [&](const char* fmt, auto... v) {
    std::snprintf(buf, sizeof buf, fmt, v...);
    out += buf;
  };
  const SupportLayerFigures& t = a.total;
  add("%s (%s): %zu layers, %zu with support\n", a.source.c_str(), a.slicer.c_str(), a.layers, a.support_layers);
  add("support          %10.1f mm extruded, %.1f mm filament (%.0f mm3), %zu paths; interface %.1f mm\n",
      t.support_length_mm, t.support_filament_mm, a.support_volume_mm3, t.support_paths, t.interface_length_mm);
  const SupportFragmentation fr = support_fragmentation(a);
  add("  paths          %10.2f per support layer, mean %.2f mm; %.1f%% of the length in %zu paths under %.1f mm\n",
      fr.paths_per_layer, fr.mean_path_mm, 100 * fr.short_length_fraction, t.short_support_paths, a.options.short_path_mm);
  add("  travel         %10zu moves into support paths, %.1f mm\n", t.support_travels, t.support_travel_mm);
  add("  corners        %10.3f per mm (turns of %.0f deg or more), turning %.1f deg per mm\n", fr.corners_per_mm,
      kSupportCornerDeg, fr.turning_deg_per_mm);
  add("  time           %10.0f s of %.0f s estimated (%.1f%%): %.0f s extruding, %.0f s travel into it\n",
      t.support_time_s + t.support_travel_time_s, t.time_s, 100 * fr.time_fraction, t.support_time_s,
      t.support_travel_time_s);
  add("object           %10.1f mm extruded, %.1f mm filament\n", t.object_length_mm, a.object_filament_mm);
  add("inside object    %10.2f mm of support centreline (%.2f%%)\n", t.inside_object_mm,
      t.support_length_mm > 0 ? 100 * t.inside_object_mm / t.support_length_mm : 0.0);
  add("spans            %10zu  max %.2f  p95 %.2f  mean %.2f mm; over d_max=%.2f: %zu (%.1f%%, %.1f mm)\n",
      t.spans.spans.count, t.spans.spans.max, t.spans.spans.p95, t.spans.spans.mean, a.options.d_max_mm,
      t.spans.over_d_max, 100 * t.spans.over_d_max_fraction, t.spans.over_d_max_length_mm);
  add("  by length      perimeter %.1f%% (%.1f of %.1f mm), infill %.1f%% (%.1f of %.1f mm) over support "
      "lie farther than d_max/2 from a contact\n",
      100 * t.spans.perimeter.fraction, t.spans.perimeter.unsupported_mm, t.spans.perimeter.over_support_mm,
      100 * t.spans.infill.fraction, t.spans.infill.unsupported_mm, t.spans.infill.over_support_mm);
  add("contact          %10.1f mm of object path on support\n", t.spans.contact_length_mm);
  add("widest gap       %10.2f mm under the object (the largest circle free of support centred on an object path "
      "over support; d_max %.2f)",
      t.widest_gap_mm, a.options.d_max_mm);
  if (t.widest_gap_layer >= 0) add(", at layer %d (%.2f, %.2f)", t.widest_gap_layer, t.widest_gap_at.x, t.widest_gap_at.y);
  add("\n");
  add("crossing angles  %10zu  mean %.1f deg; histogram per %.0f deg:", t.angles.count, t.angles.mean_deg,
      a.options.angle_bin_deg);
  for (size_t c : t.angles.histogram) add(" %zu", c);
  add("\n  at 30 deg or more: %.1f%% of all, perimeters %.1f%% of %zu, infill %.1f%% of %zu",
      100 * t.angles.at_least_30_fraction, 100 * t.angles_perimeter.at_least_30_fraction, t.angles_perimeter.count,
      100 * t.angles_infill.at_least_30_fraction, t.angles_infill.count);
  add("\nspacing          %10zu  mean %.2f  p5 %.2f  p50 %.2f  p95 %.2f mm\n", t.spacing.count, t.spacing.mean,
      t.spacing.p5, t.spacing.p50, t.spacing.p95);
  if (!per_layer || a.per_layer.empty()) return out;
  out += "\n" + support_layer_table_header();
  for (const auto& f : a.per_layer) out += support_layer_table_row(f);
  return out;
}

}  // namespace curvy

#include "curvy/settings/schema.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "curvy/core/error.hpp"

namespace curvy {

namespace {

std::string trim(std::string v) {
  const auto b = v.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = v.find_last_not_of(" \t\r\n");
  return v.substr(b, e - b + 1);
}

// A value as messages quote it: cut to 60 characters, so a 100 MB value is not
// echoed back in full.
std::string quoted(const std::string& v) {
  constexpr size_t kMax = 60;
  if (v.size() <= kMax) return "'" + v + "'";
  return "'" + v.substr(0, kMax) + "...' (" + std::to_string(v.size()) + " characters)";
}

[[noreturn]] void bad(const std::string& key, const std::string& what) {
  throw Error(ErrorKind::BadSettings, "setting '" + key + "': " + what);
}

std::string fmt_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

double parse_number(const std::string& key, const std::string& text) {
  const std::string t = trim(text);
  double v = 0;
  const auto* end = t.data() + t.size();
  const auto r = std::from_chars(t.data(), end, v);
  if (t.empty() || r.ec != std::errc() || r.ptr != end || !std::isfinite(v))
    bad(key, quoted(text) + " is not a number");
  return v;
}

long long parse_integer(const std::string& key, const std::string& text) {
  const std::string t = trim(text);
  long long v = 0;
  const auto* end = t.data() + t.size();
  const auto r = std::from_chars(t.data(), end, v);
  if (t.empty() || r.ec != std::errc() || r.ptr != end) bad(key, quoted(text) + " is not a whole number");
  return v;
}

void check_range(const SettingInfo& info, double v) {
  if (info.min <= info.max && (v < info.min || v > info.max)) {
    bad(info.key, fmt_number(v) + (info.unit.empty() ? "" : " " + info.unit) + " is out of range; allowed " +
                      fmt_number(info.min) + " .. " + fmt_number(info.max) +
                      (info.unit.empty() ? "" : " " + info.unit));
  }
}

std::string unquote(const std::string& text) {
  std::string t = trim(text);
  if (t.size() >= 2 && t.front() == '"' && t.back() == '"') t = t.substr(1, t.size() - 2);
  return t;
}

// Builders: each takes an accessor returning a reference to the field.
template <class Acc>
SettingInfo number(std::string key, std::string unit, double lo, double hi, std::string doc, Acc acc) {
  SettingInfo i{std::move(key), SettingType::Number, std::move(unit), std::move(doc), lo, hi, {}, {}, {}};
  i.get = [acc](const Settings& s) { Settings c = s; return fmt_number(acc(c)); };
  i.set = [acc, i](Settings& s, const std::string& v) {
    const double x = parse_number(i.key, v);
    check_range(i, x);
    acc(s) = x;
  };
  return i;
}

template <class Acc>
SettingInfo integer(std::string key, std::string unit, double lo, double hi, std::string doc, Acc acc) {
  SettingInfo i{std::move(key), SettingType::Integer, std::move(unit), std::move(doc), lo, hi, {}, {}, {}};
  i.get = [acc](const Settings& s) { Settings c = s; return std::to_string(acc(c)); };
  i.set = [acc, i](Settings& s, const std::string& v) {
    const long long x = parse_integer(i.key, v);
    check_range(i, double(x));
    acc(s) = static_cast<int>(x);
  };
  return i;
}

template <class Acc>
SettingInfo boolean(std::string key, std::string doc, Acc acc) {
  SettingInfo i{std::move(key), SettingType::Boolean, "", std::move(doc), 1, 0, {}, {}, {}};
  i.get = [acc](const Settings& s) { Settings c = s; return std::string(acc(c) ? "true" : "false"); };
  i.set = [acc, i](Settings& s, const std::string& v) {
    const std::string t = unquote(v);
    if (t == "true" || t == "1") acc(s) = true;
    else if (t == "false" || t == "0") acc(s) = false;
    else bad(i.key, quoted(v) + " is not a boolean; use true or false");
  };
  return i;
}

// multiline: a G-code template (lines are meant as G-code). Otherwise the text
// ends up inside a G-code comment, where a line break or another control
// character would start a live command: such text is refused.
template <class Acc>
SettingInfo text(std::string key, std::string doc, Acc acc, bool multiline = false) {
  SettingInfo i{std::move(key), SettingType::String, "", std::move(doc), 1, 0, {}, {}, {}};
  i.get = [acc](const Settings& s) { Settings c = s; return acc(c); };
  // Text is kept as given (no trimming); a literal backslash-n becomes a newline so
  // templates can be written on one command line, as in PrusaSlicer's .ini files.
  i.set = [acc, multiline, key = i.key](Settings& s, const std::string& v) {
    std::string t = v.size() >= 2 && v.front() == '"' && v.back() == '"' ? v.substr(1, v.size() - 2) : v;
    std::string out;
    for (size_t k = 0; k < t.size(); ++k) {
      if (t[k] == '\\' && k + 1 < t.size() && t[k + 1] == 'n') { out += '\n'; ++k; }
      else out += t[k];
    }
    if (!multiline)
      for (const char c : out)
        if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7f)
          bad(key, "must be one line without control characters (it is written into a G-code comment, "
                   "where a line break would start a command); only start_gcode / end_gcode take several lines");
    acc(s) = out;
  };
  return i;
}

// A choice stored as an enum: names[k] is the text of value k.
template <class E, class Acc>
SettingInfo enum_choice(std::string key, std::vector<std::pair<std::string, E>> names, std::string doc, Acc acc) {
  std::vector<std::string> choices;
  for (const auto& n : names) choices.push_back(n.first);
  SettingInfo i{std::move(key), SettingType::Choice, "", std::move(doc), 1, 0, choices, {}, {}};
  i.get = [acc, names](const Settings& s) {
    Settings c = s;
    for (const auto& [text, value] : names)
      if (acc(c) == value) return text;
    return std::string("?");
  };
  i.set = [acc, i, names](Settings& s, const std::string& v) {
    const std::string t = unquote(v);
    for (const auto& [text, value] : names)
      if (text == t) { acc(s) = value; return; }
    std::string all;
    for (const auto& c : i.choices) all += (all.empty() ? "" : ", ") + c;
    bad(i.key, quoted(t) + " is not one of: " + all);
  };
  return i;
}

template <class Acc>
SettingInfo vec3(std::string key, std::string unit, std::string doc, Acc acc) {
  SettingInfo i{std::move(key), SettingType::Vec3, std::move(unit), std::move(doc), 1, 0, {}, {}, {}};
  i.get = [acc](const Settings& s) {
    Settings c = s;
    const auto& a = acc(c);
    char buf[128];
    std::snprintf(buf, sizeof buf, "[%.10g, %.10g, %.10g]", a[0], a[1], a[2]);
    return std::string(buf);
  };
  i.set = [acc, i](Settings& s, const std::string& v) {
    std::string t = trim(v);
    if (!t.empty() && t.front() == '[') t = t.substr(1);
    if (!t.empty() && t.back() == ']') t.pop_back();
    std::array<double, 3> out{};
    std::stringstream ss(t);
    std::string part;
    int n = 0;
    while (std::getline(ss, part, ',')) {
      if (n >= 3) bad(i.key, quoted(v) + " has more than 3 numbers; use [x, y, z]");
      out[size_t(n++)] = parse_number(i.key, part);
    }
    if (n != 3) bad(i.key, quoted(v) + " needs 3 numbers; use [x, y, z]");
    acc(s) = out;
  };
  return i;
}

#define F(expr) [](Settings & s) -> decltype(auto) { return (s.expr); }

std::vector<SettingInfo> build_schema() {
  constexpr double kBig = 1e9;
  std::vector<SettingInfo> v;
  // printer
  v.push_back(text("printer.name", "printer name shown in the G-code header", F(printer.name)));
  v.push_back(number("printer.bed_x", "mm", 10, 2000, "bed size in X", F(printer.bed_x)));
  v.push_back(number("printer.bed_y", "mm", 10, 2000, "bed size in Y", F(printer.bed_y)));
  v.push_back(number("printer.max_z", "mm", 10, 2000, "maximum print height", F(printer.max_z)));
  v.push_back(number("printer.nozzle_diameter", "mm", 0.1, 2.0, "nozzle diameter", F(printer.nozzle_diameter)));
  v.push_back(number("printer.filament_diameter", "mm", 1.0, 3.5, "filament diameter", F(printer.filament_diameter)));
  v.push_back(number("printer.max_accel", "mm/s^2", 10, 100000, "acceleration used by the print-time estimate", F(printer.max_accel)));
  v.push_back(number("printer.max_jerk", "mm/s", 0, 100, "jerk (instant speed change) used by the print-time estimate", F(printer.max_jerk)));
  v.push_back(boolean("printer.emit_limits", "write the machine limits (M201 and M204 accelerations, M205 jerk) from max_accel and max_jerk, as PrusaSlicer does, so the printer and other slicers' viewers time the file as we do", F(printer.emit_limits)));
  v.push_back(number("printer.max_feedrate", "mm/s", 1, 2000, "maximum XY feedrate the print-time estimate allows (not written to the G-code)", F(printer.max_feedrate)));
  v.push_back(number("printer.z_speed", "mm/s", 0.5, 100, "speed of Z moves at layer changes", F(printer.z_speed)));
  v.push_back(text("printer.start_gcode", "start G-code; placeholders {nozzle_temp} {first_layer_nozzle_temp} {bed_temp} {first_layer_bed_temp} {bed_x} {bed_y} {filament_diameter} {layer_count} {printer_name}", F(printer.start_gcode), true));
  v.push_back(text("printer.end_gcode", "end G-code; same placeholders as start_gcode", F(printer.end_gcode), true));
  // filament
  v.push_back(number("filament.density", "g/cm^3", 0.5, 5, "filament density, for the weight estimate", F(filament.density)));
  v.push_back(number("filament.extrusion_multiplier", "", 0.5, 2, "flow factor applied to every extrusion", F(filament.extrusion_multiplier)));
  v.push_back(integer("filament.temperature", "C", 0, 450, "nozzle temperature after the first layer", F(filament.temperature)));
  v.push_back(integer("filament.first_layer_temperature", "C", 0, 450, "nozzle temperature on the first layer", F(filament.first_layer_temperature)));
  v.push_back(integer("filament.bed_temperature", "C", 0, 150, "bed temperature after the first layer", F(filament.bed_temperature)));
  v.push_back(integer("filament.first_layer_bed_temperature", "C", 0, 150, "bed temperature on the first layer", F(filament.first_layer_bed_temperature)));
  v.push_back(integer("filament.fan_percent", "%", 0, 100, "part-cooling fan speed", F(filament.fan_percent)));
  v.push_back(integer("filament.disable_fan_first_layers", "layers", 0, 1000, "fan off for this many first layers", F(filament.disable_fan_first_layers)));
  // print
  v.push_back(number("print.layer_height", "mm", 0.02, 1.0, "layer height (at most the nozzle diameter)", F(print.layer_height)));
  v.push_back(number("print.first_layer_height", "mm", 0.02, 1.0, "first layer height", F(print.first_layer_height)));
  v.push_back(integer("print.perimeters", "", 0, 50, "number of perimeter loops", F(print.perimeters)));
  v.push_back(integer("print.top_layers", "", 0, 100, "solid layers under top surfaces", F(print.top_layers)));
  v.push_back(integer("print.bottom_layers", "", 0, 100, "solid layers over bottom surfaces", F(print.bottom_layers)));
  v.push_back(number("print.infill_density", "", 0, 1, "sparse infill density (0..1)", F(print.infill_density)));
  v.push_back(number("print.infill_angle_deg", "deg", -360, 360, "sparse infill direction; 90 is the paper's f = [0, 1]; alternates by 90 per layer", F(print.infill_angle_deg)));
  v.push_back(number("print.solid_infill_angle_deg", "deg", -360, 360, "solid infill direction; alternates by 90 per layer", F(print.solid_infill_angle_deg)));
  v.push_back(number("print.infill_overlap", "", 0, 1, "overlap of infill with the innermost perimeter, fraction of its width", F(print.infill_overlap)));
  v.push_back(number("print.solid_infill_below_area", "mm^2", 0, kBig, "sparse regions smaller than this print solid", F(print.solid_infill_below_area)));
  v.push_back(number("print.external_infill_margin", "mm", 0, 20, "top/bottom skins extend this far into the sparse infill to anchor them (PrusaSlicer: 3 mm)", F(print.external_infill_margin)));
  v.push_back(number("print.extrusion_width", "mm", 0.1, 3, "width of perimeters and infill", F(print.extrusion_width)));
  v.push_back(number("print.external_perimeter_width", "mm", 0.1, 3, "width of the outermost perimeter", F(print.external_perimeter_width)));
  v.push_back(number("print.top_infill_width", "mm", 0.1, 3, "width of top solid infill", F(print.top_infill_width)));
  v.push_back(number("print.first_layer_width", "mm", 0.1, 3, "width of every extrusion on the first layer", F(print.first_layer_width)));
  v.push_back(integer("print.skirt_loops", "", 0, 100, "skirt loops around the first layer (0: none)", F(print.skirt_loops)));
  v.push_back(number("print.skirt_distance", "mm", 0, 100, "gap between skirt and object", F(print.skirt_distance)));
  v.push_back(integer("print.skirt_height", "layers", 1, 1000, "layers the skirt is printed on", F(print.skirt_height)));
  v.push_back(number("print.perimeter_speed", "mm/s", 1, 1000, "inner perimeters", F(print.perimeter_speed)));
  v.push_back(number("print.external_perimeter_speed", "mm/s", 1, 1000, "outermost perimeter", F(print.external_perimeter_speed)));
  v.push_back(number("print.infill_speed", "mm/s", 1, 1000, "sparse infill", F(print.infill_speed)));
  v.push_back(number("print.solid_infill_speed", "mm/s", 1, 1000, "solid infill", F(print.solid_infill_speed)));
  v.push_back(number("print.top_solid_infill_speed", "mm/s", 1, 1000, "top solid infill", F(print.top_solid_infill_speed)));
  v.push_back(number("print.bridge_speed", "mm/s", 1, 1000, "bridges over air", F(print.bridge_speed)));
  v.push_back(number("print.first_layer_speed", "mm/s", 1, 1000, "every extrusion on the first layer", F(print.first_layer_speed)));
  v.push_back(number("print.travel_speed", "mm/s", 1, 2000, "travel moves", F(print.travel_speed)));
  v.push_back(number("print.retract_length", "mm", 0, 20, "filament retracted before travel", F(print.retract_length)));
  v.push_back(number("print.retract_speed", "mm/s", 1, 200, "retraction speed", F(print.retract_speed)));
  v.push_back(number("print.retract_before_travel", "mm", 0, 1000, "travels shorter than this are not retracted", F(print.retract_before_travel)));
  v.push_back(number("print.z_hop", "mm", 0, 10, "lift on retracted travels (0: off)", F(print.z_hop)));
  v.push_back(boolean("print.avoid_crossing_perimeters", "travel inside an island without retracting", F(print.avoid_crossing_perimeters)));
  v.push_back(boolean("print.relative_e", "relative extrusion (M83); false: absolute (M82)", F(print.relative_e)));
  // model
  v.push_back(number("model.scale", "", 1e-6, 1e6, "uniform scale applied to the file's coordinates (file units -> mm)", F(model.scale)));
  v.push_back(enum_choice<ModelUp>("model.up", {{"z", ModelUp::Z}, {"y", ModelUp::Y}}, "the file's up axis: z, or y for +Y-up graphics models", F(model.up)));
  v.push_back(number("model.max_triangles", "", 1, 4e9, "mesh files with more triangles are refused before they are unpacked (a 3MF whose declared model data could hold more, too); --max-triangles", F(model.max_triangles)));
  v.push_back(vec3("model.rotate_deg", "deg", "extra rotation about X, then Y, then Z, after the up axis", F(model.rotate_deg)));
  // support
  v.push_back(enum_choice<SupportMode>("support.mode", {{"none", SupportMode::None}, {"zigzag", SupportMode::Zigzag}, {"curvy", SupportMode::Curvy}}, "support pattern: none (no supports), curvy (field-aligned, density from the quality field; what --supports turns on) or zigzag (the paper's baseline)", F(support.mode)));
  v.push_back(number("support.overhang_angle_deg", "deg", 0, 90, "phi_t: a face needs support when it tilts more than this from the build direction (-n_z > sin phi_t)", F(support.overhang_angle_deg)));
  v.push_back(number("support.z_gap", "mm", 0, 5, "top contact distance between support and the object above (rounded to whole layers)", F(support.z_gap)));
  v.push_back(number("support.bottom_z_gap", "mm", 0, 5, "distance between the object below and support standing on it", F(support.bottom_z_gap)));
  v.push_back(number("support.xy_gap", "mm", 0, 10, "horizontal distance between support and the object's walls", F(support.xy_gap)));
  v.push_back(number("support.xy_gap_overhang", "mm", 0, 10, "horizontal distance to the object's walls where the object above overhangs (CuraEngine's 'Minimum Support X/Y Distance', Z overrides X/Y)", F(support.xy_gap_overhang)));
  v.push_back(number("support.contact_expansion", "mm", 0, 10, "contact areas grow this far beyond the overhang so its edge is carried (PrusaSlicer 1.5 mm); never closer to the object than xy_gap / xy_gap_overhang", F(support.contact_expansion)));
  v.push_back(boolean("support.build_plate_only", "support only overhangs that can reach the bed without touching the object", F(support.build_plate_only)));
  v.push_back(number("support.min_area", "mm^2", 0, 1e6, "support islands smaller than this are dropped", F(support.min_area)));
  v.push_back(integer("support.interface_layers", "", 0, 50, "dense interface layers at the top of the support (the paper uses 0)", F(support.interface_layers)));
  v.push_back(number("support.interface_density", "", 0.05, 1, "line density of interface layers (0..1)", F(support.interface_density)));
  v.push_back(number("support.d_max", "mm", 0.3, 20, "largest centre-to-centre line pitch (the baseline zigzag's pitch; curvy where Q = 0)", F(support.d_max)));
  v.push_back(number("support.d_min_ratio", "", 0.05, 1, "curvy: d_min = ratio * d_max, the pitch where Q = 1; d_sep = d_min + (1 - D)(d_max - d_min) (paper 0.3)", F(support.d_min_ratio)));
  v.push_back(number("support.transition_width", "mm", 0, 20, "curvy: width of the band inside the object's outline where lines turn from crossing the outline at 90 deg to crossing the infill at 90 deg", F(support.transition_width)));
  v.push_back(number("support.min_path_length", "mm", 0, 50, "curvy: streamlines shorter than this are dropped (too short to print)", F(support.min_path_length)));
  v.push_back(enum_choice<SupportField>("support.field", {{"doubled_angle", SupportField::DoubledAngle}, {"paper", SupportField::Paper}}, "curvy: line-field representation: doubled_angle (cos 2t, sin 2t; default, measured smoother) or paper (angle to the infill axis)", F(support.field)));
  v.push_back(enum_choice<SupportPlacement>("support.placement", {{"stripes", SupportPlacement::Stripes}, {"streamlines", SupportPlacement::Streamlines}}, "curvy: how the lines are made: stripes (level sets of one phase field per layer across B; lines run boundary to boundary and join as a zigzag's; default) or streamlines (traced and spaced as the paper's Sec. 3.4.2, carried line by line)", F(support.placement)));
  v.push_back(enum_choice<SupportJoin>("support.join", {{"global", SupportJoin::Global}, {"paper", SupportJoin::Paper}}, "curvy: joining streamlines: global (shortest connectors first, no cycles; fewer paths) or paper (closest-end walk from the shortest line)", F(support.join)));
  v.push_back(boolean("support.clear_perimeters", "curvy: no connector runs along a perimeter of the object layer it carries (crossings stay steep; those line ends stay open)", F(support.clear_perimeters)));
  v.push_back(number("support.connector_ratio_outside", "", 0, 100, "curvy: away from the object, a connector joins two lines only when at most this many times as long as the shorter line (less material, more separate short lines); 0 joins them always (sturdier walls of support)", F(support.connector_ratio_outside)));
  v.push_back(boolean("support.gap_fill", "curvy: seed lines into every gap wider than d_sep so no gap under the object exceeds d_max", F(support.gap_fill)));
  v.push_back(boolean("support.gap_teeth", "curvy: where a part of the object's contact is still farther than d_max/2 from every joined support path, the nearest path grows a tooth (a narrow V) into it: d_max a hard limit without new paths", F(support.gap_teeth)));
  v.push_back(boolean("support.strict_d_max", "curvy: before joining, fill again with new lines under the object wherever it is farther than d_max/2 from every line (each a path of its own; support.gap_teeth closes the same gaps without new paths and is the default)", F(support.strict_d_max)));
  v.push_back(number("support.zigzag_angle_deg", "deg", -360, 360, "direction of the baseline zigzag lines (0 = along X)", F(support.zigzag_angle_deg)));
  v.push_back(number("support.width", "mm", 0.1, 3, "support line width", F(support.width)));
  v.push_back(number("support.speed", "mm/s", 1, 1000, "support printing speed", F(support.speed)));
  v.push_back(number("support.interface_speed", "mm/s", 1, 1000, "support interface printing speed", F(support.interface_speed)));
  v.push_back(number("support.max_work", "points", 1e4, 1e12, "curvy: the most streamline points the pattern may trace, estimated before it runs (support area / narrowest line pitch / step, over the layers); a larger job is refused at once instead of running for hours", F(support.max_work)));
  // quality (Sec. 3.2)
  v.push_back(enum_choice<QualitySourceKind>("quality.source", {{"auto", QualitySourceKind::Auto}, {"file", QualitySourceKind::File}, {"saliency", QualitySourceKind::Saliency}, {"uniform", QualitySourceKind::Uniform}}, "where the quality field Q comes from: auto = the file's per-vertex quality if any, else mesh saliency", F(quality.source)));
  v.push_back(number("quality.uniform_value", "", 0, 1, "Q everywhere when quality.source = uniform", F(quality.uniform_value)));
  // orientation (Sec. 3.3)
  v.push_back(enum_choice<OrientMode>("orient.mode", {{"none", OrientMode::None}, {"auto", OrientMode::Auto}}, "auto: choose the build orientation before slicing (eq. 1-2)", F(orient.mode)));
  v.push_back(enum_choice<OrientSearch>("orient.method", {{"anneal", OrientSearch::Anneal}, {"global", OrientSearch::Global}, {"both", OrientSearch::Both}}, "anneal: simulated annealing (the paper); global: deterministic sphere search + refinement; both: best of the two", F(orient.method)));
  v.push_back(number("orient.omega", "", 0, 1, "omega in eq. 1: 0 minimises support area, 1 keeps supports off high-quality faces", F(orient.omega)));
  v.push_back(number("orient.p", "", 0.01, 100, "penalty p in eq. 1 (quality enters as q^(1/p))", F(orient.p)));
  v.push_back(integer("orient.iterations", "", 1, 10000000, "simulated-annealing evaluations of the objective", F(orient.iterations)));
  v.push_back(integer("orient.seed", "", 0, 2147483647, "random seed for simulated annealing (same seed, same result)", F(orient.seed)));
  v.push_back(enum_choice<OrientGoal>("orient.objective", {{"print", OrientGoal::Print}, {"paper", OrientGoal::Paper}}, "print: only stable poses on the convex hull's facets, scored by quality (eq. 1-2), support volume, support contact, bed contact and height; paper: eq. 1-2 alone over all angles (orient.method)", F(orient.objective)));
  v.push_back(number("orient.quality_weight", "", 0, 1000, "print objective: weight of eq. 1-2 (support on high-quality surface, with omega and p)", F(orient.quality_weight)));
  v.push_back(number("orient.support_volume_weight", "", 0, 1000, "print objective: weight of the support volume over the part volume (material, time)", F(orient.support_volume_weight)));
  v.push_back(number("orient.support_contact_weight", "", 0, 1000, "print objective: weight of the support contact (overhangs plus landings on the part) over the part surface", F(orient.support_contact_weight)));
  v.push_back(number("orient.bed_contact_weight", "", 0, 1000, "print objective: weight of 1 - bed contact / largest hull facet (adhesion)", F(orient.bed_contact_weight)));
  v.push_back(number("orient.height_weight", "", 0, 1000, "print objective: weight of the build height over the bounding-box diagonal (time)", F(orient.height_weight)));
  v.push_back(number("orient.upright_weight", "", 0, 1000, "print objective: weight of (1 - cos tilt) / 2, the tilt from the model's up (model.up): figurines stand as modelled", F(orient.upright_weight)));
  v.push_back(number("orient.min_margin", "", 0, 0.5, "print objective: least centre-of-mass margin inside the contact polygon, as a fraction of sqrt(its area)", F(orient.min_margin)));
  v.push_back(number("orient.min_tip_angle_deg", "deg", 0, 45, "print objective: a stable pose must not tip over when tilted by less than this", F(orient.min_tip_angle_deg)));
  v.push_back(number("orient.min_bed_contact_mm2", "mm^2", 0, 1e6, "print objective: less footprint within the first layer is a part on a point (refused)", F(orient.min_bed_contact_mm2)));
  v.push_back(number("orient.snap_deg", "deg", 0, 20, "print objective: the placed pose this close to a stable facet is taken as resting on it", F(orient.snap_deg)));
  return v;
}

#undef F

}  // namespace

const std::vector<SettingInfo>& settings_schema() {
  static const std::vector<SettingInfo> schema = build_schema();
  return schema;
}

std::string setting_text(const Settings& s, const std::string& key) {
  const SettingInfo* i = find_setting(key);
  if (!i) throw Error(ErrorKind::BadSettings, "unknown setting '" + key + "'");
  return i->get(s);
}

const SettingInfo* find_setting(const std::string& key) {
  static const std::map<std::string, const SettingInfo*> index = [] {
    std::map<std::string, const SettingInfo*> m;
    for (const auto& i : settings_schema()) m[i.key] = &i;
    return m;
  }();
  const auto it = index.find(key);
  return it == index.end() ? nullptr : it->second;
}

}  // namespace curvy

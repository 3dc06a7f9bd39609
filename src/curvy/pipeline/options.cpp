#include "curvy/pipeline/options.hpp"

namespace curvy {

PlacementOptions placement_options(const Settings& s) {
  PlacementOptions o;
  o.scale = s.model.scale;
  o.up = s.model.up == ModelUp::Y ? UpAxis::Y : UpAxis::Z;
  o.rotate_deg = s.model.rotate_deg;
  o.bed_x_mm = s.printer.bed_x;
  o.bed_y_mm = s.printer.bed_y;
  o.max_z_mm = s.printer.max_z;
  return o;
}

SliceOptions slice_options(const Settings& s) {
  SliceOptions o;
  o.first_layer_height_mm = s.print.first_layer_height;
  o.layer_height_mm = s.print.layer_height;
  return o;
}

PrintOptions print_options(const Settings& s) {
  const auto& p = s.print;
  PrintOptions o;
  o.perimeters = p.perimeters;
  o.external_perimeter_width_mm = p.external_perimeter_width;
  o.perimeter_width_mm = p.extrusion_width;
  o.infill_width_mm = p.extrusion_width;
  o.solid_infill_width_mm = p.extrusion_width;
  o.top_infill_width_mm = p.top_infill_width;
  o.first_layer_width_mm = p.first_layer_width;
  o.top_layers = p.top_layers;
  o.bottom_layers = p.bottom_layers;
  o.infill_density = p.infill_density;
  o.infill_angle_deg = p.infill_angle_deg;
  o.solid_infill_angle_deg = p.solid_infill_angle_deg;
  o.infill_overlap = p.infill_overlap;
  o.solid_infill_below_area_mm2 = p.solid_infill_below_area;
  o.external_infill_margin_mm = p.external_infill_margin;
  o.skirt_loops = p.skirt_loops;
  o.skirt_distance_mm = p.skirt_distance;
  o.skirt_height_layers = p.skirt_height;
  o.external_perimeter_speed = p.external_perimeter_speed;
  o.perimeter_speed = p.perimeter_speed;
  o.infill_speed = p.infill_speed;
  o.solid_infill_speed = p.solid_infill_speed;
  o.top_solid_infill_speed = p.top_solid_infill_speed;
  o.bridge_speed = p.bridge_speed;
  o.first_layer_speed = p.first_layer_speed;
  o.skirt_speed = p.first_layer_speed;
  return o;
}

GcodeOptions gcode_options(const Settings& s) {
  GcodeOptions o;
  o.filament_diameter_mm = s.printer.filament_diameter;
  o.filament_density_g_cm3 = s.filament.density;
  o.extrusion_multiplier = s.filament.extrusion_multiplier;
  o.relative_e = s.print.relative_e;
  o.nozzle_temp_c = s.filament.temperature;
  o.first_layer_nozzle_temp_c = s.filament.first_layer_temperature;
  o.bed_temp_c = s.filament.bed_temperature;
  o.first_layer_bed_temp_c = s.filament.first_layer_bed_temperature;
  o.fan_percent = s.filament.fan_percent;
  o.disable_fan_first_layers = s.filament.disable_fan_first_layers;
  o.travel_speed_mm_s = s.print.travel_speed;
  o.first_layer_travel_speed_mm_s = std::min(s.print.travel_speed, 100.0);
  o.retract_length_mm = s.print.retract_length;
  o.retract_speed_mm_s = s.print.retract_speed;
  o.retract_min_travel_mm = s.print.retract_before_travel;
  o.z_hop_mm = s.print.z_hop;
  o.avoid_crossing_perimeters = s.print.avoid_crossing_perimeters;
  o.max_accel_mm_s2 = s.printer.max_accel;
  o.max_jerk_mm_s = s.printer.max_jerk;
  o.emit_limits = s.printer.emit_limits;
  o.max_feedrate_mm_s = s.printer.max_feedrate;
  o.z_speed_mm_s = s.printer.z_speed;
  o.bed_x_mm = s.printer.bed_x;
  o.bed_y_mm = s.printer.bed_y;
  o.start_template = s.printer.start_gcode;
  o.end_template = s.printer.end_gcode;
  o.printer_name = s.printer.name;
  return o;
}

SupportOptions support_options(const Settings& s) {
  SupportOptions o;
  o.overhang_angle_deg = s.support.overhang_angle_deg;
  o.z_gap_mm = s.support.z_gap;
  o.bottom_z_gap_mm = s.support.bottom_z_gap;
  o.xy_gap_mm = s.support.xy_gap;
  o.xy_gap_overhang_mm = s.support.xy_gap_overhang;
  o.contact_expansion_mm = s.support.contact_expansion;
  o.build_plate_only = s.support.build_plate_only;
  o.min_area_mm2 = s.support.min_area;
  o.interface_layers = s.support.interface_layers;
  // Islands the object prints nothing of (too thin for its external perimeter)
  // neither carry nor block support; without perimeters every island is infill.
  o.min_printed_width_mm = s.print.perimeters > 0 ? s.print.external_perimeter_width : 0.0;
  return o;
}

ZigzagOptions zigzag_options(const Settings& s) {
  ZigzagOptions o;
  o.d_max_mm = s.support.d_max;
  o.angle_deg = s.support.zigzag_angle_deg;
  o.width_mm = s.support.width;
  o.interface_density = s.support.interface_density;
  o.speed_mm_s = s.support.speed;
  o.interface_speed_mm_s = s.support.interface_speed;
  o.first_layer_speed_mm_s = s.print.first_layer_speed;
  return o;
}

CurvyOptions curvy_options(const Settings& s) {
  CurvyOptions o;
  o.print = zigzag_options(s);
  o.d_min_ratio = s.support.d_min_ratio;
  o.transition_width_mm = s.support.transition_width;
  o.min_length_mm = s.support.min_path_length;
  o.infill_angle_deg = s.print.infill_angle_deg;
  o.representation = s.support.field == SupportField::Paper ? FieldRepresentation::Paper : FieldRepresentation::DoubledAngle;
  o.join = s.support.join == SupportJoin::Paper ? JoinMethod::Paper : JoinMethod::Global;
  o.placement = s.support.placement == SupportPlacement::Streamlines ? CurvyPlacement::Streamlines : CurvyPlacement::Stripes;
  o.gap_fill = s.support.gap_fill;
  o.gap_teeth = s.support.gap_teeth;
  o.strict_d_max = s.support.strict_d_max;
  o.connectors_clear_perimeters = s.support.clear_perimeters;
  o.connector_max_ratio_outside = s.support.connector_ratio_outside;
  o.perimeter_width_mm = std::max(s.print.extrusion_width, s.print.external_perimeter_width);
  return o;
}

OrientOptions orient_options(const Settings& s) {
  OrientOptions o;
  o.omega = s.orient.omega;
  o.p = s.orient.p;
  o.overhang_angle_deg = s.support.overhang_angle_deg;
  o.method = s.orient.method == OrientSearch::Global ? OrientMethod::Global
             : s.orient.method == OrientSearch::Both ? OrientMethod::Both
                                         : OrientMethod::Anneal;
  o.iterations = s.orient.iterations;
  o.seed = uint64_t(s.orient.seed);
  o.objective = s.orient.objective == OrientGoal::Paper ? OrientObjectiveKind::Paper : OrientObjectiveKind::Print;
  o.weights = {s.orient.quality_weight, s.orient.support_volume_weight, s.orient.support_contact_weight,
               s.orient.bed_contact_weight, s.orient.height_weight, s.orient.upright_weight};
  o.min_margin = s.orient.min_margin;
  o.min_tip_angle_deg = s.orient.min_tip_angle_deg;
  o.min_bed_contact_mm2 = s.orient.min_bed_contact_mm2;
  o.first_layer_mm = s.print.first_layer_height;
  o.snap_deg = s.orient.snap_deg;
  return o;
}

}  // namespace curvy

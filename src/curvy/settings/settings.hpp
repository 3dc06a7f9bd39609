#pragma once
// Every user-facing setting, grouped by section, with its default. This is
// the one place that names settings; algorithms get typed options structs
// built from it (pipeline/options.hpp), never strings. The schema
// (schema.hpp) gives each field its key, unit, range and meaning.
#include <array>
#include <string>

namespace curvy {

struct PrinterSettings {
  std::string name = "Generic Marlin 220x220";
  double bed_x = 220;               ///< mm
  double bed_y = 220;               ///< mm
  double max_z = 250;               ///< mm
  double nozzle_diameter = 0.4;     ///< mm
  double filament_diameter = 1.75;  ///< mm
  double max_accel = 1000;          ///< mm/s^2, for the time estimate
  double max_jerk = 8;              ///< mm/s
  double z_speed = 10;              ///< mm/s
  bool emit_limits = true;          ///< write M201/M204/M205 from max_accel and max_jerk
  double max_feedrate = 200;        ///< mm/s, X/Y speed cap of the time estimate
  std::string start_gcode =
      "G28 ; home all axes\nG1 Z5 F5000 ; lift nozzle\nG92 E0\n";
  std::string end_gcode =
      "M104 S0 ; nozzle off\nM140 S0 ; bed off\nM107 ; fan off\nG91\nG1 Z5 F600\nG90\n"
      "G28 X0\nM84 ; motors off\n";
};

struct FilamentSettings {
  double density = 1.24;            ///< g/cm^3 (PLA)
  double extrusion_multiplier = 1.0;
  int temperature = 210;            ///< deg C
  int first_layer_temperature = 215;
  int bed_temperature = 60;
  int first_layer_bed_temperature = 60;
  int fan_percent = 100;
  int disable_fan_first_layers = 1;
};

struct PrintSettings {
  double layer_height = 0.2;        ///< mm
  double first_layer_height = 0.2;  ///< mm
  int perimeters = 2;
  int top_layers = 3;
  int bottom_layers = 3;
  double infill_density = 0.2;      ///< 0..1
  double infill_angle_deg = 90;     ///< paper's f = [0, 1]
  double solid_infill_angle_deg = 45;
  double infill_overlap = 0.25;     ///< fraction of the perimeter width
  double solid_infill_below_area = 70;  ///< mm^2
  double external_infill_margin = 3;    ///< mm, top/bottom skins reach this far into the sparse infill
  double extrusion_width = 0.45;    ///< mm, perimeters and infill
  double external_perimeter_width = 0.45;
  double top_infill_width = 0.40;
  double first_layer_width = 0.45;
  int skirt_loops = 0;
  double skirt_distance = 6;        ///< mm
  int skirt_height = 1;             ///< layers
  double perimeter_speed = 45;      ///< mm/s
  double external_perimeter_speed = 30;
  double infill_speed = 60;
  double solid_infill_speed = 50;
  double top_solid_infill_speed = 30;
  double bridge_speed = 30;
  double first_layer_speed = 20;
  double travel_speed = 150;
  double retract_length = 0.8;      ///< mm
  double retract_speed = 35;        ///< mm/s
  double retract_before_travel = 2; ///< mm
  double z_hop = 0;                 ///< mm
  bool avoid_crossing_perimeters = true;
  bool relative_e = true;           ///< M83
};

/// The file's up axis (model.up): +Z, or +Y for graphics models.
enum class ModelUp { Z, Y };

struct ModelSettings {
  double scale = 1.0;
  ModelUp up = ModelUp::Z;          ///< z | y
  std::array<double, 3> rotate_deg{0, 0, 0};
  /// Files with more triangles are refused before they are unpacked (MeshReadOptions).
  double max_triangles = 20e6;
};

/// The support pattern (support.mode). None: no supports (the default, as in
/// PrusaSlicer and Cura); turning supports on (`curvy slice --supports`, the
/// Studio) gives Curvy, the product's pattern; Zigzag is the paper's baseline.
enum class SupportMode { None, Zigzag, Curvy };
/// Curvy's line-field representation (support.field): (cos 2t, sin 2t), or the paper's angle.
enum class SupportField { DoubledAngle, Paper };
/// How curvy's lines are made (support.placement): level sets of a phase field, or traced.
enum class SupportPlacement { Stripes, Streamlines };
/// How curvy's lines are joined (support.join): shortest first, or the paper's walk.
enum class SupportJoin { Global, Paper };

struct SupportSettings {
  SupportMode mode = SupportMode::None;
  double overhang_angle_deg = 45;   ///< phi_t, measured from the build direction (Cura's convention)
  double z_gap = 0.2;               ///< mm between the support top and the object above
  double bottom_z_gap = 0.2;        ///< mm between the object below and support resting on it
  double xy_gap = 0.7;              ///< mm between support and the object's walls
  double xy_gap_overhang = 0.2;     ///< mm to the walls right under the object above (Cura's Z overrides X/Y)
  double contact_expansion = 1.5;   ///< mm contact areas grow beyond the overhang (PrusaSlicer 1.5, Cura 0)
  bool build_plate_only = false;    ///< support only what can reach the bed
  double min_area = 0.5;            ///< mm^2; smaller support islands are dropped
  int interface_layers = 0;         ///< dense layers at the top of the support (paper: 0)
  double interface_density = 0.7;   ///< 0..1, line density of interface layers
  double d_max = 2.0;               ///< mm, largest line pitch (the zigzag's pitch)
  double d_min_ratio = 0.3;         ///< d_min = ratio * d_max, the curvy pitch where Q = 1 (paper: 0.3)
  /// mm, curvy: band from the object's outline to the region where lines run ⊥ infill. 3 mm:
  /// the object's perimeter band (3 loops, 1.35 mm) plus d_test (1.4 mm at d_max 2), so the
  /// lines that cross the outline reach past the innermost loop before they stop at the
  /// first line along d (narrower, the innermost loop can lie between the two, unsupported).
  double transition_width = 3.0;
  double min_path_length = 1.0;     ///< mm, curvy: shorter streamlines are dropped
  /// curvy: away from the object, connectors at most this many times the shorter line (0: always)
  double connector_ratio_outside = 0;
  SupportField field = SupportField::DoubledAngle;  ///< curvy field representation: doubled_angle | paper
  SupportPlacement placement = SupportPlacement::Stripes;  ///< curvy lines: stripes (level sets of a phase field) | streamlines (traced, the paper's)
  SupportJoin join = SupportJoin::Global;  ///< curvy line joining: global (shortest first, no cycles) | paper (closest-end walk)
  bool clear_perimeters = true;     ///< curvy: connectors never run along the carried perimeters
  bool gap_fill = true;             ///< curvy: seed into every gap wider than d_sep (d_max a hard limit)
  bool gap_teeth = true;           ///< curvy: teeth from the joined paths into every gap under the object wider than d_max
  bool strict_d_max = false;        ///< curvy: a second gap fill under the object wherever a line is farther than d_max/2
  double zigzag_angle_deg = 0;      ///< baseline zigzag direction (0 = along X)
  double width = 0.4;               ///< mm, support line width
  double speed = 50;                ///< mm/s
  double interface_speed = 50;      ///< mm/s
  /// curvy: the most streamline points the pattern may trace, estimated from the support
  /// area before it runs (estimate_curvy_work); a job above it is refused at once
  double max_work = 5e7;
};

/// Where Q comes from (quality.source).
enum class QualitySourceKind {
  Auto,      ///< the file's per-vertex quality if any, else mesh saliency
  File,      ///< the file's (or --quality's) per-vertex quality
  Saliency,  ///< mesh saliency
  Uniform    ///< quality.uniform_value everywhere
};

struct QualitySettings {
  QualitySourceKind source = QualitySourceKind::Auto;  ///< auto | file | saliency | uniform
  double uniform_value = 0.0;       ///< Q when source = uniform
  bool operator==(const QualitySettings&) const = default;
};

/// What the build orientation minimises (orient.objective).
enum class OrientGoal {
  Print,  ///< stable poses on hull facets: quality (eq. 1-2), support volume and contact, bed contact, height
  Paper   ///< eq. 1-2 alone over all (alpha, beta), as in the paper (Sec. 3.3)
};

/// Whether the build orientation is chosen before slicing (orient.mode).
enum class OrientMode { None, Auto };
/// The orientation search (orient.method): the paper's annealing (Sec. 3.3), a deterministic
/// sphere search with refinement, or the better of the two.
enum class OrientSearch { Anneal, Global, Both };

struct OrientSettings {
  OrientMode mode = OrientMode::None;       ///< none | auto (optimise before slicing)
  OrientSearch method = OrientSearch::Anneal;  ///< anneal (paper, Sec. 3.3) | global (deterministic) | both
  double omega = 1.0;               ///< eq. 1 weight: 0 = support area only, 1 = quality only
  double p = 1.0;                   ///< eq. 1 penalty exponent (q^(1/p))
  int iterations = 4000;            ///< simulated-annealing objective evaluations
  int seed = 1;                     ///< random seed (reproducible)
  OrientGoal objective = OrientGoal::Print;  ///< print | paper
  double quality_weight = 1.0;      ///< print objective: eq. 1-2 term
  double support_volume_weight = 1.0;   ///< support volume / part volume
  double support_contact_weight = 0.5;  ///< support contact / part surface
  double bed_contact_weight = 0.25;     ///< 1 - bed contact / largest hull facet
  double height_weight = 0.1;           ///< build height / bbox diagonal
  double upright_weight = 1.2;          ///< (1 - cos tilt) / 2, tilt from the model's up
  double min_margin = 0.05;         ///< CoM margin as a fraction of the contact polygon's size
  double min_tip_angle_deg = 3;     ///< a pose must not tip over when tilted less than this
  double min_bed_contact_mm2 = 0.5; ///< less is a part on a point
  double snap_deg = 5;              ///< the placed pose this close to a stable facet counts as on it
};

struct Settings {
  PrinterSettings printer;
  FilamentSettings filament;
  PrintSettings print;
  ModelSettings model;
  SupportSettings support;
  QualitySettings quality;
  OrientSettings orient;
};

}  // namespace curvy

#include "curvy/gcode/writer.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>


#include "curvy/core/error.hpp"
#include "curvy/core/version.hpp"
#include "curvy/gcode/reader.hpp"
#include "curvy/gcode/stats.hpp"

namespace curvy {

namespace {

/// A travel that runs outside its group's travel area for more than this (mm) needs a retraction.
constexpr double kTravelOutsideTolMm = 0.01;
/// Written precision: 3 decimals for XYZ (micrometres), 5 for E, 3 for F (mm/min).
constexpr double kXyzScale = 1e3;
constexpr double kEScale = 1e5;
constexpr double kFeedScale = 1e3;

double round_to(double v, double scale) { return std::round(v * scale) / scale; }

void append_fixed(std::string& s, double v, int decimals) {
  if (v == 0) v = 0;  // no "-0.000"
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  s.append(buf, r.ptr);
}

/// append_fixed for a value already rounded to `decimals` (10^decimals = scale):
/// integer digits, no to_chars. Falls back to append_fixed for anything else.
void append_rounded(std::string& s, double v, int decimals, double scale) {
  const double scaled = v * scale;
  if (!(std::abs(scaled) < 1e15)) { append_fixed(s, v, decimals); return; }
  long long n = std::llround(scaled);
  if (std::abs(scaled - double(n)) > 1e-6) { append_fixed(s, v, decimals); return; }
  char buf[32];
  char* const end = buf + sizeof buf;
  char* p = end;
  const bool negative = n < 0;
  if (negative) n = -n;
  for (int d = 0; d < decimals; ++d) {
    *--p = char('0' + n % 10);
    n /= 10;
  }
  *--p = '.';
  do {
    *--p = char('0' + n % 10);
    n /= 10;
  } while (n > 0);
  if (negative) *--p = '-';
  s.append(p, end);
}

/// Shortest text that reads back as the same double.
void append_shortest(std::string& s, double v) {
  if (v == 0) v = 0;
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

std::string shortest(double v) {
  std::string s;
  append_shortest(s, v);
  return s;
}

/// PrusaSlicer's duration format: "1d 2h 3m 4s", leading zero units left out.
std::string format_duration(double seconds) {
  long long t = std::llround(std::max(0.0, seconds));
  const long long d = t / 86400, h = (t / 3600) % 24, m = (t / 60) % 60, s = t % 60;
  std::string out;
  if (d > 0) out += std::to_string(d) + "d ";
  if (d > 0 || h > 0) out += std::to_string(h) + "h ";
  if (d > 0 || h > 0 || m > 0) out += std::to_string(m) + "m ";
  out += std::to_string(s) + "s";
  return out;
}

using Placeholders = std::vector<std::pair<std::string, std::string>>;

/// Replaces {name} placeholders; an unknown one is a settings error.
std::string expand_template(const std::string& tpl, const char* which, const Placeholders& values) {
  std::string out;
  size_t pos = 0;
  while (pos < tpl.size()) {
    const size_t open = tpl.find('{', pos);
    if (open == std::string::npos) { out.append(tpl, pos, std::string::npos); break; }
    out.append(tpl, pos, open - pos);
    const size_t close = tpl.find('}', open);
    std::string known;
    for (const auto& [k, v] : values) known += (known.empty() ? "{" : ", {") + k + "}";
    if (close == std::string::npos)
      throw Error(ErrorKind::BadSettings, std::string(which) + ": '{' at byte " + std::to_string(open) +
                                              " is not closed; known placeholders: " + known);
    const std::string name = tpl.substr(open + 1, close - open - 1);
    const std::string* value = nullptr;
    for (const auto& [k, v] : values)
      if (k == name) value = &v;
    if (!value)
      throw Error(ErrorKind::BadSettings, std::string(which) + ": unknown placeholder {" + name +
                                              "}; known placeholders: " + known);
    out += *value;
    pos = close + 1;
  }
  if (!out.empty() && out.back() != '\n') out += '\n';
  return out;
}

/// Text made safe inside a `;` comment: line breaks as \n / \r, other control
/// characters as '?', so nothing after the `;` can become a command.
std::string comment_safe(const std::string& t) {
  std::string o;
  o.reserve(t.size());
  for (const char c : t) {
    if (c == '\n') o += "\\n";
    else if (c == '\r') o += "\\r";
    else if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7f) o += '?';
    else o += c;
  }
  return o;
}

/// True if a line of `gcode` (outside comments) starts with command `code`, e.g. "M190".
bool has_command(const std::string& gcode, std::string_view code) {
  size_t pos = 0;
  while (pos < gcode.size()) {
    size_t end = gcode.find('\n', pos);
    if (end == std::string::npos) end = gcode.size();
    size_t i = pos;
    while (i < end && (gcode[i] == ' ' || gcode[i] == '\t')) ++i;
    bool match = end - i >= code.size();
    for (size_t k = 0; match && k < code.size(); ++k)
      match = std::toupper(static_cast<unsigned char>(gcode[i + k])) == code[k];
    if (match) {
      const size_t after = i + code.size();
      if (after == end || !std::isdigit(static_cast<unsigned char>(gcode[after]))) return true;
    }
    pos = end + 1;
  }
  return false;
}

void check_options(const GcodeOptions& o) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v))
      throw Error(ErrorKind::BadSettings, std::string("gcode option ") + name + " = " + shortest(v) +
                                              " must be a positive number");
  };
  auto non_negative = [](double v, const char* name) {
    if (!(v >= 0) || !std::isfinite(v))
      throw Error(ErrorKind::BadSettings, std::string("gcode option ") + name + " = " + shortest(v) +
                                              " must be zero or positive");
  };
  positive(o.filament_diameter_mm, "filament_diameter_mm");
  positive(o.filament_density_g_cm3, "filament_density_g_cm3");
  positive(o.extrusion_multiplier, "extrusion_multiplier");
  positive(o.travel_speed_mm_s, "travel_speed_mm_s");
  positive(o.first_layer_travel_speed_mm_s, "first_layer_travel_speed_mm_s");
  positive(o.retract_speed_mm_s, "retract_speed_mm_s");
  positive(o.z_speed_mm_s, "z_speed_mm_s");
  positive(o.max_accel_mm_s2, "max_accel_mm_s2");
  positive(o.max_feedrate_mm_s, "max_feedrate_mm_s");
  non_negative(o.max_jerk_mm_s, "max_jerk_mm_s");
  non_negative(o.retract_length_mm, "retract_length_mm");
  non_negative(o.retract_min_travel_mm, "retract_min_travel_mm");
  non_negative(o.z_hop_mm, "z_hop_mm");
  if (o.fan_percent < 0 || o.fan_percent > 100)
    throw Error(ErrorKind::BadSettings, "gcode option fan_percent = " + std::to_string(o.fan_percent) +
                                            " must be between 0 and 100");
}

bool printable(const ExtrusionPath& p) { return p.points.size() >= 2; }

// Calls f(group, index) for the groups of a layer view in print order: the layer's leading
// skirt groups, the inserted groups, the rest (insert_support_groups' order).
template <class F>
void for_each_group(const LayerView& v, F&& f) {
  const auto& own = v.layer->groups;
  size_t at = 0;
  while (at < own.size() && !own[at].paths.empty() && own[at].paths.front().role == ExtrusionRole::Skirt) ++at;
  size_t gi = 0;
  for (size_t k = 0; k < at; ++k) f(own[k], gi++);
  if (v.inserted)
    for (const PathGroup& g : *v.inserted) f(g, gi++);
  for (size_t k = at; k < own.size(); ++k) f(own[k], gi++);
}

bool layer_printable(const LayerView& v) {
  bool any = false;
  for_each_group(v, [&](const PathGroup& g, size_t) {
    for (const ExtrusionPath& p : g.paths) any = any || printable(p);
  });
  return any;
}

/// The estimator's limits per the options.
KinematicLimits limits_of(const GcodeOptions& o) {
  KinematicLimits lim{o.max_accel_mm_s2, o.max_jerk_mm_s};
  lim.max_feedrate_mm_s = o.max_feedrate_mm_s;
  return lim;
}

/// Renders the body (everything but the header) and times its moves as it goes:
/// the moves of each piece between layer changes are kept only until the piece
/// is timed (for M73) and folded into the totals, not all to the end.
class Writer {
 public:
  explicit Writer(const GcodeOptions& o)
      : o_(o), lim_(limits_of(o)), totals_(o.filament_diameter_mm, o.filament_density_g_cm3, lim_) {}

  void start(const Placeholders& values);
  void layer(const LayerView& v, size_t n);
  void finish(const Placeholders& values);
  /// After finish: the totals of every move.
  GcodeStats stats(size_t layers) { return totals_.finish(type_names, layers); }

  std::string body;
  /// Where each layer starts (offset into body).
  std::vector<size_t> layer_marks;
  /// Estimated seconds of the moves before each layer mark, and after the last
  /// (the estimator's rules per piece; the head stops for the Z move between them).
  std::vector<double> piece_s;
  std::vector<std::string> type_names{std::string()};  ///< moves' type table; 0 = none yet

 private:
  void line(std::string_view s) { body.append(s); body += '\n'; }
  void record(const CompactMove& m) { moves_.push_back(m), ++move_count_; }
  void close_piece();
  void move(bool travel, std::optional<double> x, std::optional<double> y, std::optional<double> z,
            double e, double feed_mm_s);
  void travel_to(double x, double y, bool same_group, const PathGroup& g, double speed);
  void path(const ExtrusionPath& p, size_t layer_index, size_t group, size_t index);
  void run_template(const std::string& text, const char* which);
  bool leaves_area(const geo::ExPolygons& area, double x, double y);
  bool inside_area(const geo::ExPolygons& area, double x, double y) const;
  std::uint32_t intern(const std::string& type);

  const GcodeOptions& o_;
  KinematicLimits lim_;
  std::vector<CompactMove> moves_;  ///< the moves since the last layer mark
  size_t move_count_ = 0;
  CompactMoveStats totals_;
  Vec3d pos_;
  double e_abs_ = 0;          ///< the E register as written (absolute mode)
  double f_written_ = -1;     ///< last F written (mm/min), -1 when unknown
  double reader_feed_ = 0;    ///< the feed a reader holds (mm/s)
  std::string type_;          ///< last ;TYPE: written
  std::uint32_t type_id_ = 0; ///< its index in type_names
  /// Bounding boxes of the rings of the travel area last tested (per ExPolygon: contour box).
  const geo::ExPolygons* boxed_area_ = nullptr;
  std::vector<geo::BBox2> area_boxes_;
  std::vector<double> cut_params_;  ///< scratch for leaves_area
  double width_ = -1;         ///< last ;WIDTH: written
  std::optional<ExtrusionRole> role_;
  bool retracted_ = false;
  std::optional<bool> fan_on_;
  size_t layer_n_ = 0;
};

void Writer::move(bool travel, std::optional<double> x, std::optional<double> y, std::optional<double> z,
                  double e, double feed_mm_s) {
  Vec3d to = pos_;
  if (x) to.x = round_to(*x, kXyzScale);
  if (y) to.y = round_to(*y, kXyzScale);
  if (z) to.z = round_to(*z, kXyzScale);
  double e_written = 0, e_new_abs = e_abs_;
  if (o_.relative_e) {
    e_written = round_to(e, kEScale);
    e_new_abs = e_abs_ + e_written;  // the E register a reader keeps
  } else {
    e_new_abs = round_to(e_abs_ + e, kEScale);
    e_written = e_new_abs - e_abs_;
  }
  const bool xy = to.x != pos_.x || to.y != pos_.y;
  if (!xy && to.z == pos_.z && e_written == 0) return;  // nothing would move
  std::string& s = body;
  s += travel ? "G0" : "G1";
  if (xy) {
    s += " X"; append_rounded(s, to.x, 3, kXyzScale);
    s += " Y"; append_rounded(s, to.y, 3, kXyzScale);
  }
  if (to.z != pos_.z) { s += " Z"; append_rounded(s, to.z, 3, kXyzScale); }
  if (e_written != 0) { s += " E"; append_rounded(s, o_.relative_e ? e_written : e_new_abs, 5, kEScale); }
  const double f = round_to(feed_mm_s * 60.0, kFeedScale);
  if (f != f_written_) {
    s += " F"; append_shortest(s, f);
    f_written_ = f;
    reader_feed_ = f / 60.0;
  }
  s += '\n';
  record(CompactMove{pos_, to, e_written, reader_feed_, type_id_});
  pos_ = to;
  e_abs_ = e_new_abs;
}

void Writer::run_template(const std::string& text, const char* which) {
  line(";TYPE:Custom");
  type_ = "Custom";
  type_id_ = intern(type_);
  body += text;
  GcodeParseState st;
  st.pos = pos_;
  st.e = e_abs_;
  st.feed_mm_s = reader_feed_;
  st.absolute_xyz = true;
  st.absolute_e = !o_.relative_e;
  st.type = type_;
  ParsedGcode parsed = parse_gcode_text(text, which, st);
  for (const GcodeMove& m : parsed.moves) record(CompactMove{m.from, m.to, m.e, m.feed_mm_s, intern(m.type)});
  pos_ = parsed.end_state.pos;
  e_abs_ = parsed.end_state.e;
  reader_feed_ = parsed.end_state.feed_mm_s;
  type_ = parsed.end_state.type;
  type_id_ = intern(type_);
  f_written_ = -1;
  role_.reset();
}

void Writer::start(const Placeholders& values) {
  const std::string tpl = expand_template(o_.start_template, "start_template", values);
  const bool bed_wait = !has_command(tpl, "M190"), nozzle_wait = !has_command(tpl, "M109");
  // Heat before anything can extrude: set both, then wait for both.
  if (bed_wait) line("M140 S" + std::to_string(o_.first_layer_bed_temp_c) + " ; set bed temperature");
  if (nozzle_wait) line("M104 S" + std::to_string(o_.first_layer_nozzle_temp_c) + " ; set nozzle temperature");
  if (bed_wait) line("M190 S" + std::to_string(o_.first_layer_bed_temp_c) + " ; wait for bed temperature");
  if (nozzle_wait) line("M109 S" + std::to_string(o_.first_layer_nozzle_temp_c) + " ; wait for nozzle temperature");
  line("G21 ; millimetres");
  line("G90 ; absolute coordinates");
  line(o_.relative_e ? "M83 ; relative extrusion" : "M82 ; absolute extrusion");
  run_template(tpl, "start_template");
  // The template may have changed modes; set ours again and reset E.
  line("G90");
  line(o_.relative_e ? "M83" : "M82");
  line("G92 E0");
  e_abs_ = 0;
}

std::uint32_t Writer::intern(const std::string& type) {
  for (size_t i = 0; i < type_names.size(); ++i)
    if (type_names[i] == type) return std::uint32_t(i);
  type_names.push_back(type);
  return std::uint32_t(type_names.size() - 1);
}

/// Whether (x, y) (units) is inside `area` or on its boundary.
bool Writer::inside_area(const geo::ExPolygons& area, double x, double y) const {
  const geo::Point p{std::llround(x), std::llround(y)};
  for (size_t i = 0; i < area.size(); ++i) {
    const geo::BBox2& b = area_boxes_[i];
    if (p.X < b.min_x || p.X > b.max_x || p.Y < b.min_y || p.Y > b.max_y) continue;
    if (geo::contains(area[i], p)) return true;
  }
  return false;
}

/// Whether the straight travel from pos_ to (x, y) runs outside `area` for more
/// than kTravelOutsideTolMm: the segment is cut where it crosses the rings'
/// edges and the midpoint of each piece is tested (boundary counts as inside).
bool Writer::leaves_area(const geo::ExPolygons& area, double x, double y) {
  if (area.empty()) return true;
  if (boxed_area_ != &area) {
    boxed_area_ = &area;
    area_boxes_.clear();
    for (const auto& e : area) area_boxes_.push_back(geo::bbox(e.contour));
  }
  const geo::Point pa = geo::to_point({pos_.x, pos_.y}), pb = geo::to_point({x, y});
  const double ax = double(pa.X), ay = double(pa.Y), dx = double(pb.X) - ax, dy = double(pb.Y) - ay;
  const geo::Coord lo_x = std::min(pa.X, pb.X), hi_x = std::max(pa.X, pb.X);
  const geo::Coord lo_y = std::min(pa.Y, pb.Y), hi_y = std::max(pa.Y, pb.Y);
  std::vector<double>& ts = cut_params_;
  ts.clear();
  auto cut_ring = [&](const geo::Path& ring) {
    for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
      const geo::Point& p = ring[j];
      const geo::Point& q = ring[i];
      if (std::max(p.X, q.X) < lo_x || std::min(p.X, q.X) > hi_x || std::max(p.Y, q.Y) < lo_y ||
          std::min(p.Y, q.Y) > hi_y)
        continue;
      const double ex = double(q.X - p.X), ey = double(q.Y - p.Y);
      const double den = dx * ey - dy * ex;
      if (den == 0) continue;  // parallel: the midpoint tests decide
      const double px = double(p.X) - ax, py = double(p.Y) - ay;
      const double t = (px * ey - py * ex) / den, u = (px * dy - py * dx) / den;
      if (t > 0 && t < 1 && u >= 0 && u <= 1) ts.push_back(t);
    }
  };
  for (size_t i = 0; i < area.size(); ++i) {
    const geo::BBox2& b = area_boxes_[i];
    if (b.max_x < lo_x || b.min_x > hi_x || b.max_y < lo_y || b.min_y > hi_y) continue;
    cut_ring(area[i].contour);
    for (const auto& h : area[i].holes) cut_ring(h);
  }
  std::sort(ts.begin(), ts.end());
  ts.push_back(1.0);
  const double len_mm = std::hypot(dx, dy) / geo::kUnitsPerMm;
  double outside = 0, t0 = 0;
  for (const double t1 : ts) {
    if (t1 > t0) {
      const double tm = 0.5 * (t0 + t1);
      if (!inside_area(area, ax + tm * dx, ay + tm * dy)) {
        outside += (t1 - t0) * len_mm;
        if (outside > kTravelOutsideTolMm) return true;
      }
    }
    t0 = t1;
  }
  return false;
}

void Writer::travel_to(double x, double y, bool same_group, const PathGroup& g, double speed) {
  x = round_to(x, kXyzScale);
  y = round_to(y, kXyzScale);
  const double dist = std::hypot(x - pos_.x, y - pos_.y);
  if (dist == 0) return;
  const bool retract = !retracted_ && o_.retract_length_mm > 0 && dist > o_.retract_min_travel_mm &&
                       (!o_.avoid_crossing_perimeters || !same_group || leaves_area(g.travel_area, x, y));
  if (retract) {
    move(false, {}, {}, {}, -o_.retract_length_mm, o_.retract_speed_mm_s);
    retracted_ = true;
  }
  const bool hop = retracted_ && o_.z_hop_mm > 0;
  const double z = pos_.z;
  if (hop) move(false, {}, {}, z + o_.z_hop_mm, 0, o_.z_speed_mm_s);
  move(true, x, y, {}, 0, speed);
  if (hop) move(false, {}, {}, z, 0, o_.z_speed_mm_s);
}

void Writer::path(const ExtrusionPath& p, size_t layer_index, size_t group, size_t index) {
  if (!(p.width_mm > 0) || !(p.height_mm > 0) || !(p.speed_mm_s > 0) || !std::isfinite(p.width_mm) ||
      !std::isfinite(p.height_mm) || !std::isfinite(p.speed_mm_s))
    throw Error(ErrorKind::BadInput, "layer " + std::to_string(layer_index) + " group " + std::to_string(group) +
                                         " path " + std::to_string(index) + ": width " + shortest(p.width_mm) + ", height " +
                                         shortest(p.height_mm) + ", speed " + shortest(p.speed_mm_s) +
                                         " must all be positive (a bug in the stage that made the path)");
  if (!role_ || *role_ != p.role) {
    type_ = std::string(role_name(p.role));
    type_id_ = intern(type_);
    body += ";TYPE:";
    line(type_);
    role_ = p.role;
  }
  if (p.width_mm != width_) {
    line(";WIDTH:" + shortest(p.width_mm));
    width_ = p.width_mm;
  }
  if (retracted_) {
    move(false, {}, {}, {}, o_.retract_length_mm, o_.retract_speed_mm_s);
    retracted_ = false;
  }
  const double per_mm =
      o_.extrusion_multiplier * filament_per_mm(p.width_mm, p.height_mm, o_.filament_diameter_mm);
  const size_t n = p.points.size() + (p.closed ? 1 : 0);
  for (size_t i = 1; i < n; ++i) {
    const geo::Point& q = p.points[i % p.points.size()];
    const double x = geo::unscaled(q.X), y = geo::unscaled(q.Y);
    const double len = std::hypot(round_to(x, kXyzScale) - pos_.x, round_to(y, kXyzScale) - pos_.y);
    move(false, x, y, {}, per_mm * len, p.speed_mm_s);
  }
}

void Writer::layer(const LayerView& v, size_t n) {
  const LayerToolpaths& l = *v.layer;
  layer_n_ = n;
  close_piece();
  layer_marks.push_back(body.size());
  line(";LAYER_CHANGE");
  line(";Z:" + shortest(round_to(l.print_z, kXyzScale)));
  line(";HEIGHT:" + shortest(l.height_mm));
  line(";LAYER:" + std::to_string(n));
  if (n == 1) {
    if (o_.nozzle_temp_c != o_.first_layer_nozzle_temp_c) line("M104 S" + std::to_string(o_.nozzle_temp_c));
    if (o_.bed_temp_c != o_.first_layer_bed_temp_c) line("M140 S" + std::to_string(o_.bed_temp_c));
  }
  const bool fan = o_.fan_percent > 0 && static_cast<long long>(n) >= o_.disable_fan_first_layers;
  if (!fan_on_ || *fan_on_ != fan) {
    line(fan ? "M106 S" + std::to_string(static_cast<int>(std::lround(2.55 * o_.fan_percent))) : "M107");
    fan_on_ = fan;
  }
  move(false, {}, {}, l.print_z, 0, o_.z_speed_mm_s);
  const double travel = n == 0 ? o_.first_layer_travel_speed_mm_s : o_.travel_speed_mm_s;
  for_each_group(v, [&](const PathGroup& g, size_t gi) {
    bool in_group = false;
    for (size_t pi = 0; pi < g.paths.size(); ++pi) {
      const ExtrusionPath& p = g.paths[pi];
      if (!printable(p)) continue;
      travel_to(geo::unscaled(p.points.front().X), geo::unscaled(p.points.front().Y), in_group, g, travel);
      in_group = true;
      path(p, l.index, gi, pi);
    }
  });
}

void Writer::finish(const Placeholders& values) {
  // Retract before the end template so the nozzle does not ooze while it parks.
  if (!retracted_ && o_.retract_length_mm > 0 && move_count_ > 0) {
    move(false, {}, {}, {}, -o_.retract_length_mm, o_.retract_speed_mm_s);
    retracted_ = true;
  }
  run_template(expand_template(o_.end_template, "end_template", values), "end_template");
  close_piece();
}

void Writer::close_piece() {
  std::vector<TimedMove> t;
  t.reserve(moves_.size());
  for (const CompactMove& m : moves_) t.push_back({m.to - m.from, m.e, m.feed_mm_s});
  piece_s.push_back(estimate_time_s(t, lim_));
  totals_.add(moves_.data(), moves_.size());
  moves_.clear();
}

std::string m73(double done_s, double total_s) {
  const double frac = total_s > 0 ? std::clamp(done_s / total_s, 0.0, 1.0) : 1.0;
  const long p = static_cast<long>(std::floor(100 * frac + 1e-9));
  const long r = std::lround(std::max(0.0, total_s - done_s) / 60);
  return "M73 P" + std::to_string(p) + " R" + std::to_string(r) + "\n";
}

/// The limits the estimate assumes, as PrusaSlicer writes them. No M203 (feedrates): a
/// viewer that does not know the firmware reads it in mm/min (PrusaSlicer's G-code viewer
/// takes a file of another slicer as RepRap flavour: M203 X200 became 3.3 mm/s and its
/// estimate of the bunny 24 h), and every move's F is below the cap anyway.
std::string limits_block(const GcodeOptions& o) {
  const std::string a = shortest(std::round(o.max_accel_mm_s2)), j = shortest(o.max_jerk_mm_s);
  std::string t;
  t += "M201 X" + a + " Y" + a + " ; sets maximum accelerations, mm/sec^2\n";
  t += "M204 P" + a + " R" + a + " T" + a + " ; sets acceleration (P, T) and retract acceleration (R), mm/sec^2\n";
  t += "M205 X" + j + " Y" + j + " ; sets the jerk limits, mm/sec\n";
  return t;
}

std::string totals_block(const GcodeStats& s) {
  std::string t;
  t += "; filament used [mm] = "; append_fixed(t, s.filament_mm, 2); t += '\n';
  t += "; filament used [cm3] = "; append_fixed(t, s.filament_cm3, 3); t += '\n';
  t += "; filament used [g] = "; append_fixed(t, s.filament_g, 3); t += '\n';
  t += "; estimated printing time (normal mode) = " + format_duration(s.print_time_s) + '\n';
  return t;
}

}  // namespace

double filament_per_mm(double width_mm, double height_mm, double filament_diameter_mm) {
  if (!(filament_diameter_mm > 0))
    throw Error(ErrorKind::BadSettings, "filament diameter " + shortest(filament_diameter_mm) +
                                            " mm must be positive");
  const double bead = std::max(0.0, (width_mm - height_mm) * height_mm + kPi * height_mm * height_mm / 4);
  return bead / (kPi * filament_diameter_mm * filament_diameter_mm / 4);
}

GcodeStats write_gcode(std::ostream& out, const std::vector<LayerToolpaths>& layers, const GcodeOptions& opt,
                       const std::vector<std::pair<std::string, std::string>>& settings_dump) {
  return write_gcode(out, layers.size(), [&](size_t i) { return LayerView{&layers[i], nullptr}; }, opt, settings_dump);
}

namespace {

/// A G-code as rendered, in pieces: the header (with the limits and the first
/// M73), the body with the M73 line due at each of its layer marks, the tail.
struct Rendered {
  std::string head, body, last, tail;
  std::vector<size_t> marks;
  std::vector<std::string> m73;  ///< one per mark
  GcodeStats stats;
  size_t size() const {
    size_t n = head.size() + body.size() + last.size() + tail.size();
    for (const auto& m : m73) n += m.size();
    return n;
  }
};

Rendered render(size_t layer_count, const LayerSource& layer, const GcodeOptions& opt,
                const std::vector<std::pair<std::string, std::string>>& settings_dump) {
  check_options(opt);
  std::vector<size_t> printed;       // indices of the layers with something to print
  std::vector<double> printed_h;     // and their heights
  // About 30 bytes of text per path point (plus travels): reserving avoids
  // re-copying the growing body.
  size_t points = 0;
  for (size_t i = 0; i < layer_count; ++i) {
    const LayerView v = layer(i);
    if (!layer_printable(v)) continue;
    printed.push_back(i);
    printed_h.push_back(v.layer->height_mm);
    for_each_group(v, [&](const PathGroup& g, size_t) {
      for (const ExtrusionPath& p : g.paths) points += p.points.size() + 4;
    });
  }
  const Placeholders values = {
      {"nozzle_temp", std::to_string(opt.nozzle_temp_c)},
      {"first_layer_nozzle_temp", std::to_string(opt.first_layer_nozzle_temp_c)},
      {"bed_temp", std::to_string(opt.bed_temp_c)},
      {"first_layer_bed_temp", std::to_string(opt.first_layer_bed_temp_c)},
      {"bed_x", shortest(opt.bed_x_mm)},
      {"bed_y", shortest(opt.bed_y_mm)},
      {"filament_diameter", shortest(opt.filament_diameter_mm)},
      {"layer_count", std::to_string(printed.size())},
      {"printer_name", opt.printer_name},
  };
  Writer w(opt);
  w.body.reserve(32 * points + 4096);
  w.start(values);
  for (size_t n = 0; n < printed.size(); ++n) w.layer(layer(printed[n]), n);
  w.finish(values);

  Rendered r;
  r.stats = w.stats(printed.size());
  const GcodeStats& stats = r.stats;
  const double layer_h = printed.empty() ? 0 : printed_h[std::min<size_t>(1, printed.size() - 1)];
  std::string& head = r.head;
  head = std::string("; generated by Curvy ") + kVersion + " (" + comment_safe(opt.printer_name) + ")\n";
  head += ";FLAVOR:Marlin\n";
  head += ";TIME:" + std::to_string(std::llround(stats.print_time_s)) + '\n';
  head += ";Filament used: "; append_fixed(head, stats.filament_mm / 1000.0, 5); head += "m\n";
  head += ";Layer height: " + shortest(layer_h) + '\n';
  head += ";LAYER_COUNT:" + std::to_string(printed.size()) + '\n';
  head += totals_block(stats);
  head += '\n';
  // M73 progress from the time of the moves before each layer change.
  const std::vector<double>& piece_s = w.piece_s;  // one per mark, and the piece after the last
  std::vector<double> done_s;
  double total_s = 0;
  for (size_t k = 0; k < w.layer_marks.size(); ++k) {
    total_s += piece_s[k];
    done_s.push_back(total_s);
  }
  total_s += piece_s.back();
  if (opt.emit_limits) head += limits_block(opt);
  head += m73(0, total_s);
  for (size_t k = 0; k < w.layer_marks.size(); ++k) r.m73.push_back(m73(done_s[k], total_s));
  r.last = m73(total_s, total_s) + '\n';
  r.tail = totals_block(stats);
  for (const auto& [key, value] : settings_dump) r.tail += "; " + comment_safe(key) + " = " + comment_safe(value) + '\n';
  r.marks = std::move(w.layer_marks);
  r.body = std::move(w.body);
  return r;
}

/// The pieces of `r` in file order, each to put(std::string_view).
template <class Put>
void emit(const Rendered& r, Put&& put) {
  const std::string_view body = r.body;
  put(std::string_view(r.head));
  size_t pos = 0;
  for (size_t k = 0; k < r.marks.size(); ++k) {
    put(body.substr(pos, r.marks[k] - pos));
    put(std::string_view(r.m73[k]));
    pos = r.marks[k];
  }
  put(body.substr(pos));
  put(std::string_view(r.last));
  put(std::string_view(r.tail));
}

}  // namespace

GcodeStats write_gcode(std::ostream& out, size_t layer_count, const LayerSource& layer, const GcodeOptions& opt,
                       const std::vector<std::pair<std::string, std::string>>& settings_dump) {
  // Straight from the pieces to the stream: no copy of the whole text.
  const Rendered r = render(layer_count, layer, opt, settings_dump);
  emit(r, [&](std::string_view p) { out.write(p.data(), static_cast<std::streamsize>(p.size())); });
  if (!out)
    throw Error(ErrorKind::Io, "writing G-code failed (disk full or stream closed); check the output location");
  return r.stats;
}

GcodeStats write_gcode(std::string& text, size_t layer_count, const LayerSource& layer, const GcodeOptions& opt,
                       const std::vector<std::pair<std::string, std::string>>& settings_dump) {
  const Rendered r = render(layer_count, layer, opt, settings_dump);
  text.clear();
  text.reserve(r.size());
  emit(r, [&](std::string_view p) { text.append(p); });
  return r.stats;
}

}  // namespace curvy

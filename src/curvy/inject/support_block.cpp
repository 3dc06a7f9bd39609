#include "curvy/inject/support_block.hpp"

#include <cmath>
#include <cstdio>

#include "curvy/gcode/writer.hpp"
#include "curvy/inject/inject.hpp"

namespace curvy {

namespace {

/// `v` with at most `decimals` decimals, no trailing zeros ("12.5", "-0.8", "3").
void append_num(std::string& s, double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string_view t(buf);
  if (t.find('.') != std::string_view::npos) {
    while (!t.empty() && t.back() == '0') t.remove_suffix(1);
    if (!t.empty() && t.back() == '.') t.remove_suffix(1);
  }
  if (t == "-0") t = "0";
  s += t;
}

class BlockWriter {
 public:
  BlockWriter(std::string& out, const TheirLayer& l, const BlockOptions& o) : out_(out), o_(o), l_(l) {
    pos_ = l.state.pos;
    e_ = l.state.absolute_e ? l.state.e_register : 0;
    retracted_ = l.state.retracted;
  }

  void line(std::string_view s) { out_ += s; out_ += '\n'; }

  void move(const char* g, const double* x, const double* y, const double* z, double de, double feed_mm_s) {
    std::string& s = out_;
    s += g;
    Vec3d to = pos_;
    if (x) { to.x = std::round(*x * 1000) / 1000; s += " X"; append_num(s, to.x, 3); }
    if (y) { to.y = std::round(*y * 1000) / 1000; s += " Y"; append_num(s, to.y, 3); }
    if (z) { to.z = std::round(*z * 1000) / 1000; s += " Z"; append_num(s, to.z, 3); }
    double written = 0;
    if (de != 0) {
      const double before = e_;
      e_ = l_.state.absolute_e ? std::round((e_ + de) * 1e5) / 1e5 : e_ + std::round(de * 1e5) / 1e5;
      written = l_.state.absolute_e ? e_ - before : std::round(de * 1e5) / 1e5;
      s += " E";
      append_num(s, l_.state.absolute_e ? e_ : written, 5);
    }
    const double f = std::round(feed_mm_s * 60);
    if (f != f_) {
      s += " F";
      append_num(s, f, 0);
      f_ = f;
    }
    s += '\n';
    timed.push_back({to - pos_, written, f / 60});
    if (written > 0 && (to.x != pos_.x || to.y != pos_.y)) filament += written;
    pos_ = to;
  }

  void retract() {
    if (retracted_ || !(o_.retract_length_mm > 0)) return;
    if (o_.firmware_retraction) line("G10");
    else move("G1", nullptr, nullptr, nullptr, -o_.retract_length_mm, o_.retract_speed_mm_s);
    retracted_ = true;
  }
  void unretract() {
    if (!retracted_) return;
    if (o_.firmware_retraction) line("G11");
    else if (o_.retract_length_mm > 0) move("G1", nullptr, nullptr, nullptr, o_.retract_length_mm, o_.retract_speed_mm_s);
    retracted_ = false;
  }

  /// Travel to (x, y) at height z, with retraction (and z-hop) when `retract`.
  void travel(double x, double y, double z, bool retract_it, double speed) {
    if (retract_it) retract();
    const bool hop = retracted_ && o_.z_hop_mm > 0;
    if (hop) {
      const double zh = std::max(pos_.z, z) + o_.z_hop_mm;
      if (zh != pos_.z) move("G1", nullptr, nullptr, &zh, 0, o_.z_speed_mm_s);
    }
    if (x != pos_.x || y != pos_.y) move("G0", &x, &y, nullptr, 0, speed);
    if (std::round(z * 1000) / 1000 != pos_.z) move("G1", nullptr, nullptr, &z, 0, o_.z_speed_mm_s);
  }

  void path(const ExtrusionPath& p) {
    unretract();
    const double per_mm = o_.extrusion_multiplier * filament_per_mm(p.width_mm, p.height_mm, o_.filament_diameter_mm);
    const size_t n = p.points.size() + (p.closed ? 1 : 0);
    for (size_t i = 1; i < n; ++i) {
      const geo::Point& q = p.points[i % p.points.size()];
      const double x = geo::unscaled(q.X), y = geo::unscaled(q.Y);
      const double len = std::hypot(std::round(x * 1000) / 1000 - pos_.x, std::round(y * 1000) / 1000 - pos_.y);
      move("G1", &x, &y, nullptr, per_mm * len, p.speed_mm_s);
    }
  }

  const Vec3d& pos() const { return pos_; }
  bool retracted() const { return retracted_; }
  double e() const { return e_; }

  std::vector<TimedMove> timed;
  double filament = 0;

 private:
  std::string& out_;
  const BlockOptions& o_;
  const TheirLayer& l_;
  Vec3d pos_;
  double e_ = 0;
  double f_ = -1;
  bool retracted_ = false;
};

/// Whether the straight travel from a to b runs outside `area` (sampled every 0.25 mm).
bool leaves_area(const geo::ExPolygons& area, const Vec3d& a, double bx, double by) {
  if (area.empty()) return true;
  const double len = std::hypot(bx - a.x, by - a.y);
  const int n = std::max(2, int(std::ceil(len / 0.25)));
  for (int i = 1; i < n; ++i) {
    const double t = double(i) / n;
    if (!geo::contains(area, geo::to_point({a.x + t * (bx - a.x), a.y + t * (by - a.y)}))) return true;
  }
  return false;
}

}  // namespace

BlockResult write_support_block(std::string& out, const TheirLayer& layer, bool first_layer,
                                const std::vector<PathGroup>& groups, const BlockOptions& opt,
                                const KinematicLimits& limits) {
  BlockWriter w(out, layer, opt);
  BlockResult r;
  const double travel = first_layer ? opt.first_layer_travel_speed_mm_s : opt.travel_speed_mm_s;
  w.line(std::string(kInjectBegin) + " (layer " + std::to_string(layer.index) + ")");
  w.line(opt.feature_comment);
  double width = -1;
  bool started = false;
  for (const PathGroup& g : groups) {
    bool in_group = false;
    for (const ExtrusionPath& p : g.paths) {
      if (p.points.size() < 2) continue;
      if (opt.width_comments && p.width_mm != width) {
        std::string s = ";WIDTH:";
        append_num(s, p.width_mm, 4);
        w.line(s);
        if (!started) {
          s = ";HEIGHT:";
          append_num(s, p.height_mm, 4);
          w.line(s);
        }
        width = p.width_mm;
      }
      const double x = geo::unscaled(p.points.front().X), y = geo::unscaled(p.points.front().Y);
      const double dist = std::hypot(x - w.pos().x, y - w.pos().y);
      // Into the block and between islands: always retracted (the travel may cross their
      // walls); inside an island only when it is long and leaves the island.
      const bool retract = !started || !in_group ||
                           (dist > opt.retract_min_travel_mm && leaves_area(g.travel_area, w.pos(), x, y));
      w.travel(x, y, layer.print_z, retract, travel);
      w.path(p);
      started = in_group = true;
      ++r.paths;
    }
  }
  // Back to where their G-code left the machine, as it was.
  const MachineState& st = layer.state;
  w.travel(st.pos.x, st.pos.y, st.pos.z, true, travel);
  if (!st.retracted) w.unretract();
  std::string s;
  if (st.absolute_e && std::abs(w.e() - st.e_register) > 1e-9) {
    s = "G92 E";
    append_num(s, st.e_register, 5);
    w.line(s);
  }
  if (st.feed_mm_s > 0) {
    s = "G1 F";
    append_num(s, std::round(st.feed_mm_s * 60), 0);
    w.line(s);
  }
  if (opt.width_comments && st.width_mm > 0) {
    s = ";WIDTH:";
    append_num(s, st.width_mm, 6);
    w.line(s);
  }
  if (!layer.type_line.empty()) w.line(layer.type_line);
  w.line(kInjectEnd);
  r.filament_mm = w.filament;
  r.time_s = estimate_time_s(w.timed, limits);
  return r;
}

}  // namespace curvy

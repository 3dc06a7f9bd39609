#include "curvy/gcode/reader.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>

#include "curvy/core/error.hpp"

namespace curvy {

namespace {

/// Extruding moves whose Z differs by more than this (mm) start a new inferred layer.
constexpr double kLayerZTolMm = 1e-6;
/// At most this many words are read from one command line.
constexpr int kMaxWords = 16;
/// G2/G3 arcs become chords that stay within this (mm) of the arc.
constexpr double kArcTolMm = 0.01;
/// No arc is cut into more chords than this, so one line cannot make a million moves:
/// a full circle needs it from a radius of about 2 m on (beyond any bed).
constexpr int kMaxArcChords = 1000;
constexpr double kInchMm = 25.4;

/// One parameter of a command: a letter and, usually, a number.
struct Word {
  char letter = 0;
  double value = 0;
  bool has_value = false;
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool is_alpha(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }
char upper(char c) { return (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c; }

/// Lenient number for comment values (;Z:, ;WIDTH:): false if not a finite number.
bool comment_number(std::string_view s, double& out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && std::isfinite(out);
}

/// A line cut into its code (checksum and blanks removed) and its comment (after the first ';').
struct SplitLine {
  std::string_view code, comment;
  bool has_comment = false;
};

SplitLine split_line(std::string_view text) {
  if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  SplitLine l;
  l.code = text;
  const size_t semi = text.find(';');
  if (semi != std::string_view::npos) {
    l.code = text.substr(0, semi);
    l.comment = text.substr(semi + 1);
    l.has_comment = true;
  }
  const size_t star = l.code.find('*');  // checksum
  if (star != std::string_view::npos) l.code = l.code.substr(0, star);
  l.code = trim(l.code);
  return l;
}

/// The kind of a layer comment (trimmed comment text), or None.
enum class Marker { None, Prusa, Simplify3D, Cura };
Marker layer_marker(std::string_view t) {
  if (t == "LAYER_CHANGE" || t == "CHANGE_LAYER") return Marker::Prusa;  // PrusaSlicer; OrcaSlicer, Bambu Studio
  if (t.starts_with("layer ") && t.size() > 6 && std::isdigit(static_cast<unsigned char>(t[6])))
    return Marker::Simplify3D;  // "; layer 3, Z = 0.600"
  if (t.starts_with("LAYER:")) return Marker::Cura;
  return Marker::None;
}

/// A whole-line comment `; key = value`: true and the trimmed parts, else false.
bool key_value(std::string_view c, std::string_view& key, std::string_view& value) {
  if (c.empty() || c.front() != ' ') return false;
  const size_t eq = c.find(" = ");
  if (eq == std::string_view::npos) return false;
  key = trim(c.substr(0, eq));
  value = trim(c.substr(eq + 3));
  return true;
}

/// The first pass: layer comments anywhere, and the last filament diameter.
struct Prescan {
  GcodeFacts facts;
  void line(std::string_view text) {
    const SplitLine l = split_line(text);
    if (!l.has_comment) return;
    if (layer_marker(trim(l.comment)) != Marker::None) facts.layer_markers = true;
    std::string_view k, v;
    if (l.code.empty() && key_value(l.comment, k, v) && k == "filament_diameter") facts.filament_diameter = v;
  }
};

/// Builds a ParsedGcode from the stream (the in-memory API).
struct CollectSink : GcodeSink {
  ParsedGcode out;
  void move(const GcodeMove& m) override { out.moves.push_back(m); }
  void layer_end(size_t layer, double z_mm) override {
    out.layer_z.resize(std::max(out.layer_z.size(), layer + 1));
    out.layer_z[layer] = z_mm;
  }
  void header_comment(std::string_view line) override { out.header_comments.emplace_back(line); }
  void key_value(std::string_view k, std::string_view v) override { out.key_values.emplace_back(k, v); }
  void command(const GcodeCommand& c) override { out.commands.push_back(c); }
};

class Parser {
 public:
  Parser(std::string source, const GcodeParseState& start, const GcodeFacts& facts, GcodeSink& sink)
      : source_(std::move(source)), st_(start), markers_(facts.layer_markers), sink_(sink) {
    sink_.start(facts);
  }

  void line(std::string_view text, size_t line_no);
  /// Ends the last layer; returns the state after the last line.
  GcodeParseState finish();

 private:
  [[noreturn]] void fail(const std::string& what, std::string_view text) const;
  void comment(std::string_view c, bool whole_line, std::string_view raw);
  void command(std::string_view code, std::string_view raw);
  int words(std::string_view params, Word* out, bool values_optional, std::string_view raw) const;
  void move(const Word* w, int n);
  void arc(const Word* w, int n, bool ccw, std::string_view raw);
  void emit(const Vec3d& to, double e);
  void set_position(const Word* w, int n);
  void home(const Word* w, int n);
  void record_command(const char* code, const Word* w, int n, bool wait);
  void start_layer();
  void marker_layer(bool prusa);
  void end_layer();

  std::string source_;
  GcodeParseState st_;
  size_t line_no_ = 0;
  bool seen_code_ = false;
  bool prusa_layers_ = false;   ///< ;LAYER_CHANGE seen: ;LAYER:n are then ignored
  /// The file has layer comments (from the first pass): layers start at them; else a
  /// layer starts wherever the Z of extrusion changes.
  const bool markers_;
  int layer_ = -1;
  double width_ = 0, height_ = 0;
  double unit_ = 1;                ///< mm per file unit: 25.4 after G20, 1 after G21
  size_t moves_ = 0;               ///< moves given to the sink
  size_t moves_at_marker_ = SIZE_MAX;  ///< moves when the last layer marker was read
  /// Print Z of the current layer (NaN until known: ;Z:, or its first extrusion) and
  /// the machine Z when its marker was read (the fallback).
  double layer_z_ = std::numeric_limits<double>::quiet_NaN(), marker_z_ = 0;
  GcodeMove move_;  ///< reused for every move (its type string keeps its buffer)
  GcodeSink& sink_;
};

void Parser::fail(const std::string& what, std::string_view text) const {
  std::string shown(text.substr(0, 80));
  throw Error(ErrorKind::BadInput, source_ + ":" + std::to_string(line_no_) + ": " + what + " in '" + shown +
                                       "'; fix or regenerate the G-code");
}

void Parser::line(std::string_view text, size_t line_no) {
  line_no_ = line_no;
  if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  const SplitLine l = split_line(text);
  if (l.has_comment) comment(l.comment, l.code.empty(), text);
  if (l.code.empty()) return;
  seen_code_ = true;
  command(l.code, text);
}

void Parser::end_layer() {
  if (layer_ >= 0) sink_.layer_end(static_cast<size_t>(layer_), std::isnan(layer_z_) ? marker_z_ : layer_z_);
}

void Parser::start_layer() {
  end_layer();
  layer_z_ = std::numeric_limits<double>::quiet_NaN();
  marker_z_ = st_.pos.z;
  ++layer_;
}

/// A layer marker of any slicer. Several markers with no move between them
/// (OrcaSlicer writes ;LAYER_CHANGE and ; CHANGE_LAYER) are one layer.
void Parser::marker_layer(bool prusa) {
  if (prusa) prusa_layers_ = true;
  if (moves_at_marker_ == moves_ && layer_ >= 0) return;
  moves_at_marker_ = moves_;
  start_layer();
}

/// Simplify3D's "; feature NAME" and OrcaSlicer / Bambu Studio's "; FEATURE: NAME"
/// (also Orca's ";TYPE:" names) as PrusaSlicer's feature names.
std::string other_slicer_feature(std::string_view name) {
  std::string t(name);
  for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  struct Alias {
    const char* from;
    const char* prusa;
  };
  static const Alias kAliases[] = {
      // OrcaSlicer / Bambu Studio
      {"outer wall", "External perimeter"}, {"inner wall", "Perimeter"}, {"overhang wall", "Overhang perimeter"},
      {"sparse infill", "Internal infill"}, {"internal solid infill", "Solid infill"},
      {"top surface", "Top solid infill"}, {"bottom surface", "Solid infill"}, {"bridge", "Bridge infill"},
      {"internal bridge", "Bridge infill"}, {"gap infill", "Gap fill"}, {"support", "Support material"},
      {"support interface", "Support material interface"}, {"support transition", "Support material"},
      {"skirt", "Skirt/Brim"}, {"brim", "Skirt/Brim"}, {"prime tower", "Wipe tower"}, {"ironing", "Ironing"},
      {"custom", "Custom"},
      // Simplify3D
      {"outer perimeter", "External perimeter"}, {"inner perimeter", "Perimeter"}, {"infill", "Internal infill"},
      {"solid layer", "Solid infill"}, {"dense support", "Support material interface"}, {"gap fill", "Gap fill"},
      {"skirt/brim", "Skirt/Brim"}, {"prime pillar", "Wipe tower"}, {"ooze shield", "Custom"},
  };
  for (const Alias& a : kAliases)
    if (t == a.from) return a.prusa;
  return std::string(name);
}

void Parser::comment(std::string_view c, bool whole_line, std::string_view raw) {
  if (whole_line && !seen_code_) sink_.header_comment(raw);
  std::string_view key, value;
  if (whole_line && key_value(c, key, value)) sink_.key_value(key, value);
  const std::string_view t = trim(c);
  double v = 0;
  const Marker marker = layer_marker(t);
  if (t.starts_with("TYPE:")) {
    st_.type = normalise_feature_type(other_slicer_feature(trim(t.substr(5))));
  } else if (t.starts_with("FEATURE:")) {  // OrcaSlicer, Bambu Studio
    st_.type = normalise_feature_type(other_slicer_feature(trim(t.substr(8))));
  } else if (t.starts_with("feature ")) {  // Simplify3D
    st_.type = other_slicer_feature(trim(t.substr(8)));
  } else if (marker == Marker::Prusa) {
    marker_layer(true);
  } else if (marker == Marker::Simplify3D) {
    marker_layer(true);
    const size_t z = t.find("Z = ");
    if (z != std::string_view::npos && comment_number(t.substr(z + 4), v)) layer_z_ = v;
  } else if (marker == Marker::Cura) {
    if (!prusa_layers_) start_layer();
  } else if (t.starts_with("Z:") || t.starts_with("Z_HEIGHT:")) {
    if (prusa_layers_ && layer_ >= 0 && comment_number(t.substr(t.find(':') + 1), v)) layer_z_ = v;
  } else if (t.starts_with("LAYER_HEIGHT:")) {
    if (comment_number(t.substr(13), v)) height_ = v;
  } else if (t.starts_with("HEIGHT:")) {
    if (comment_number(t.substr(7), v)) height_ = v;
  } else if (t.starts_with("WIDTH:") || t.starts_with("LINE_WIDTH:")) {  // LINE_WIDTH: Orca, Bambu
    if (comment_number(t.substr(t.find(':') + 1), v)) width_ = v;
  }
}

int Parser::words(std::string_view params, Word* out, bool values_optional, std::string_view raw) const {
  int n = 0;
  const char* p = params.data();
  const char* end = p + params.size();
  while (p < end) {
    if (*p == ' ' || *p == '\t') { ++p; continue; }
    if (!is_alpha(*p)) fail(std::string("unexpected character '") + *p + "'", raw);
    if (n == kMaxWords) fail("too many parameters", raw);
    Word& w = out[n++];
    w.letter = upper(*p++);
    if (p == end || *p == ' ' || *p == '\t' || is_alpha(*p)) {
      if (!values_optional) fail(std::string("parameter ") + w.letter + " has no number", raw);
      continue;
    }
    const char* num = (*p == '+') ? p + 1 : p;
    // Fixed notation: G-code has no exponents, so "Y5E-0.1" is Y5 then E-0.1.
    const auto r = std::from_chars(num, end, w.value, std::chars_format::fixed);
    if (r.ec != std::errc()) fail(std::string("malformed number after ") + w.letter, raw);
    if (!std::isfinite(w.value)) fail(std::string("non-finite number after ") + w.letter, raw);
    p = r.ptr;
    if (p < end && *p != ' ' && *p != '\t' && !is_alpha(*p))
      fail(std::string("malformed number after ") + w.letter, raw);
    w.has_value = true;
  }
  return n;
}

void Parser::command(std::string_view code, std::string_view raw) {
  // Optional line number "N123".
  if (upper(code.front()) == 'N' && code.size() > 1 && std::isdigit(static_cast<unsigned char>(code[1]))) {
    size_t i = 1;
    while (i < code.size() && std::isdigit(static_cast<unsigned char>(code[i]))) ++i;
    code = trim(code.substr(i));
    if (code.empty()) return;
  }
  const char letter = upper(code.front());
  if (letter != 'G' && letter != 'M') return;  // T, S, ... : nothing we track
  size_t i = 1;
  int number = 0;
  bool digits = false;
  while (i < code.size() && std::isdigit(static_cast<unsigned char>(code[i]))) {
    number = number * 10 + (code[i] - '0');
    digits = true;
    if (number > 100000) fail("command number too large", raw);
    ++i;
  }
  if (!digits) return;
  if (i < code.size() && code[i] == '.') return;  // G29.1 and the like: not a motion we read
  const std::string_view params = code.substr(i);
  Word w[kMaxWords];
  if (letter == 'G') {
    switch (number) {
      case 0:
      case 1: move(w, words(params, w, false, raw)); break;
      case 2:
      case 3: arc(w, words(params, w, false, raw), number == 3, raw); break;
      case 20: unit_ = kInchMm; break;
      case 21: unit_ = 1; break;
      case 28: home(w, words(params, w, true, raw)); break;
      case 90: st_.absolute_xyz = st_.absolute_e = true; break;  // Marlin: G90 also sets E absolute
      case 91: st_.absolute_xyz = st_.absolute_e = false; break;
      case 92: set_position(w, words(params, w, false, raw)); break;
      default: break;
    }
    return;
  }
  switch (number) {
    case 82: st_.absolute_e = true; break;
    case 83: st_.absolute_e = false; break;
    case 104: record_command("M104", w, words(params, w, true, raw), false); break;
    case 109: record_command("M109", w, words(params, w, true, raw), true); break;
    case 140: record_command("M140", w, words(params, w, true, raw), false); break;
    case 190: record_command("M190", w, words(params, w, true, raw), true); break;
    case 106: record_command("M106", w, words(params, w, true, raw), false); break;
    case 107: record_command("M107", w, 0, false); break;
    // The machine limits PrusaSlicer writes (and ours with printer.emit_limits): what a
    // time estimate of the file should assume.
    case 201: record_command("M201", w, words(params, w, true, raw), false); break;
    case 203: record_command("M203", w, words(params, w, true, raw), false); break;
    case 204: record_command("M204", w, words(params, w, true, raw), false); break;
    case 205: record_command("M205", w, words(params, w, true, raw), false); break;
    default: break;
  }
}

void Parser::record_command(const char* code, const Word* w, int n, bool wait) {
  GcodeCommand c;
  c.code = code;
  c.value = std::strcmp(code, "M106") == 0 ? 255.0 : 0.0;
  bool has_s = false;
  for (int i = 0; i < n; ++i) {
    if (!w[i].has_value) continue;
    c.params.emplace_back(w[i].letter, w[i].value);
    if (w[i].letter == 'S') { c.value = w[i].value; has_s = true; }
    if (w[i].letter == 'R' && wait && !has_s) c.value = w[i].value;  // M109 R: wait, also when cooling
  }
  c.before_move = moves_;
  c.line = line_no_;
  sink_.command(c);
}

void Parser::move(const Word* w, int n) {
  Vec3d to = st_.pos;
  double e = 0;
  bool axis = false;
  for (int i = 0; i < n; ++i) {
    const double v = w[i].value * unit_;
    switch (w[i].letter) {
      case 'X': to.x = st_.absolute_xyz ? v : to.x + v; axis = true; break;
      case 'Y': to.y = st_.absolute_xyz ? v : to.y + v; axis = true; break;
      case 'Z': to.z = st_.absolute_xyz ? v : to.z + v; axis = true; break;
      case 'E':
        e = st_.absolute_e ? v - st_.e : v;
        st_.e = st_.absolute_e ? v : st_.e + v;
        axis = true;
        break;
      case 'F': st_.feed_mm_s = v / 60.0; break;
      default: break;
    }
  }
  if (!axis) return;
  if (to == st_.pos && e == 0) return;
  emit(to, e);
}

void Parser::emit(const Vec3d& to, double e) {
  GcodeMove& m = move_;
  m.from = st_.pos;
  m.to = to;
  m.e = e;
  m.feed_mm_s = st_.feed_mm_s;
  m.type = st_.type;
  m.width_mm = width_;
  m.height_mm = height_;
  m.line = line_no_;
  m.e_register = st_.e;
  m.absolute_e = st_.absolute_e;
  if (m.extrudes()) {
    if (markers_) {
      if (layer_ >= 0 && std::isnan(layer_z_)) layer_z_ = to.z;
    } else if (layer_ < 0 || std::abs(to.z - layer_z_) > kLayerZTolMm) {
      // No layer comments: a layer starts wherever the Z of extrusion changes.
      start_layer();
      layer_z_ = to.z;
    }
  }
  m.layer = layer_;
  sink_.move(m);
  ++moves_;
  st_.pos = to;
}

/// G2 (clockwise) / G3 (counter-clockwise) in the XY plane, centre by I/J (offsets from
/// the start) or radius R (R < 0: the arc of more than 180 degrees); Z and E change
/// linearly along it (a helix). Cut into chords within kArcTolMm of the arc; a start and
/// end at different distances from the centre (round-off in the file) blend linearly.
/// End equal to start with I/J is a full circle.
void Parser::arc(const Word* w, int n, bool ccw, std::string_view raw) {
  Vec3d to = st_.pos;
  double e_word = 0, i_off = 0, j_off = 0, r = 0;
  bool has_e = false, has_ij = false, has_r = false;
  for (int k = 0; k < n; ++k) {
    const double v = w[k].value * unit_;
    switch (w[k].letter) {
      case 'X': to.x = st_.absolute_xyz ? v : to.x + v; break;
      case 'Y': to.y = st_.absolute_xyz ? v : to.y + v; break;
      case 'Z': to.z = st_.absolute_xyz ? v : to.z + v; break;
      case 'E': e_word = v, has_e = true; break;
      case 'I': i_off = v, has_ij = true; break;
      case 'J': j_off = v, has_ij = true; break;
      case 'R': r = v, has_r = true; break;
      case 'F': st_.feed_mm_s = v / 60.0; break;
      default: break;
    }
  }
  const Vec3d from = st_.pos;
  double e = 0;
  if (has_e) {
    e = st_.absolute_e ? e_word - st_.e : e_word;
    st_.e = st_.absolute_e ? e_word : st_.e + e_word;
  }
  const double dx = to.x - from.x, dy = to.y - from.y, chord = std::hypot(dx, dy);
  Vec2d c;
  if (has_ij) {
    c = {from.x + i_off, from.y + j_off};
  } else if (has_r) {
    if (chord == 0) fail("arc with R needs an end point different from its start", raw);
    const double ar = std::abs(r);
    if (chord > 2 * ar * (1 + 1e-6) + 1e-6) fail("arc radius R is smaller than half the distance to its end", raw);
    const double h = std::sqrt(std::max(0.0, ar * ar - chord * chord / 4));
    // The centre lies left of start->end for a CCW arc under 180 degrees (and for CW over 180).
    const double side = (ccw == (r > 0)) ? 1.0 : -1.0;
    c = {from.x + dx / 2 - side * h * dy / chord, from.y + dy / 2 + side * h * dx / chord};
  } else {
    fail("arc without I/J or R", raw);
  }
  const double r0 = std::hypot(from.x - c.x, from.y - c.y), r1 = std::hypot(to.x - c.x, to.y - c.y);
  if (!(r0 > 0) || !(r1 > 0)) {  // degenerate: a straight move
    if (!(to == from && e == 0)) emit(to, e);
    return;
  }
  const double a0 = std::atan2(from.y - c.y, from.x - c.x), a1 = std::atan2(to.y - c.y, to.x - c.x);
  double sweep = a1 - a0;  // signed, CCW positive
  if (ccw && sweep <= 0) sweep += 2 * kPi;
  if (!ccw && sweep >= 0) sweep -= 2 * kPi;
  const double rmax = std::max(r0, r1);
  // Sagitta r (1 - cos(step / 2)) <= tol.
  const double step = rmax > kArcTolMm ? 2 * std::acos(1 - kArcTolMm / rmax) : kPi / 2;
  // Clamped as a double, then cast: a radius of 1e95 mm makes the step 0 and the count
  // infinite (found by fuzz_gcode, UBSan), a NaN centre makes it NaN.
  const double want = std::ceil(std::abs(sweep) / step);
  const int chords =
      want >= 1 ? (want < kMaxArcChords ? static_cast<int>(want) : kMaxArcChords) : (want < 1 ? 1 : kMaxArcChords);
  double e_done = 0;
  for (int k = 1; k <= chords; ++k) {
    const double f = double(k) / chords;
    Vec3d p;
    if (k == chords) {
      p = to;
    } else {
      const double a = a0 + sweep * f, rr = r0 + (r1 - r0) * f;
      p = {c.x + rr * std::cos(a), c.y + rr * std::sin(a), from.z + (to.z - from.z) * f};
    }
    const double ek = e * f - e_done;
    e_done += ek;
    emit(p, ek);
  }
}

void Parser::set_position(const Word* w, int n) {
  if (n == 0) {
    st_.pos = {};
    st_.e = 0;
    return;
  }
  for (int i = 0; i < n; ++i) {
    switch (w[i].letter) {
      case 'X': st_.pos.x = w[i].value * unit_; break;
      case 'Y': st_.pos.y = w[i].value * unit_; break;
      case 'Z': st_.pos.z = w[i].value * unit_; break;
      case 'E': st_.e = w[i].value * unit_; break;
      default: break;
    }
  }
}

void Parser::home(const Word* w, int n) {
  bool any = false;
  for (int i = 0; i < n; ++i) {
    switch (w[i].letter) {
      case 'X': st_.pos.x = 0; any = true; break;
      case 'Y': st_.pos.y = 0; any = true; break;
      case 'Z': st_.pos.z = 0; any = true; break;
      default: break;
    }
  }
  if (!any) st_.pos = {};
}

GcodeParseState Parser::finish() {
  end_layer();
  return st_;
}

/// Calls f(line) for every line of the text.
template <class F>
void for_each_line(std::string_view text, F&& f) {
  size_t pos = 0;
  while (pos < text.size()) {
    const void* nl = std::memchr(text.data() + pos, '\n', text.size() - pos);
    const size_t end = nl ? static_cast<size_t>(static_cast<const char*>(nl) - text.data()) : text.size();
    f(text.substr(pos, end - pos));
    pos = end + 1;
  }
}

/// Longest line a file may have (a G-code line is under 100 bytes; a settings dump line
/// a few kB): beyond it the file is not G-code, and memory stays bounded.
constexpr size_t kMaxLineBytes = size_t(16) << 20;

std::ifstream open_gcode(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(ErrorKind::BadInput, "G-code file '" + path.string() + "' is a directory, not a file");
  std::ifstream f(path, std::ios::binary);
  if (!f)
    throw Error(ErrorKind::Io, "cannot open G-code file '" + path.string() + "'; check the path and permissions");
  return f;
}

/// Calls f(line) for every line of the file, reading it in blocks (memory: one block
/// and the longest line).
template <class F>
void for_each_file_line(const std::filesystem::path& path, F&& f) {
  std::ifstream in = open_gcode(path);
  std::vector<char> buf(size_t(1) << 20);
  std::string carry;  // the unfinished line at the end of the last block
  size_t lines = 0;
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const size_t n = static_cast<size_t>(in.gcount());
    if (n == 0) break;
    std::string_view block(buf.data(), n);
    size_t pos = 0;
    while (pos < block.size()) {
      const void* nl = std::memchr(block.data() + pos, '\n', block.size() - pos);
      if (!nl) break;
      const size_t end = static_cast<size_t>(static_cast<const char*>(nl) - block.data());
      ++lines;
      if (carry.empty()) {
        f(block.substr(pos, end - pos));
      } else {
        carry.append(block.data() + pos, end - pos);
        f(std::string_view(carry));
        carry.clear();
      }
      pos = end + 1;
    }
    carry.append(block.data() + pos, block.size() - pos);
    if (carry.size() > kMaxLineBytes)
      throw Error(ErrorKind::BadInput, path.string() + ":" + std::to_string(lines + 1) +
                                           ": a line longer than 16 MiB; this is not G-code");
  }
  if (in.bad()) throw Error(ErrorKind::Io, "read error on '" + path.string() + "'; check the file");
  if (!carry.empty()) f(std::string_view(carry));
}

}  // namespace

std::string normalise_feature_type(const std::string& type) {
  struct Alias {
    const char* cura;
    const char* prusa;
  };
  static const Alias kAliases[] = {
      {"WALL-OUTER", "External perimeter"},
      {"WALL-INNER", "Perimeter"},
      {"SKIN", "Solid infill"},
      {"FILL", "Internal infill"},
      {"SUPPORT", "Support material"},
      {"SUPPORT-INTERFACE", "Support material interface"},
      {"SUPPORT-ROOF", "Support material interface"},
      {"SUPPORT-BOTTOM", "Support material interface"},
      {"SKIRT", "Skirt/Brim"},
  };
  for (const Alias& a : kAliases)
    if (type == a.cura) return a.prusa;
  return type;
}

const std::string* find_comment_value(const ParsedGcode& g, std::string_view key) {
  for (auto it = g.key_values.rbegin(); it != g.key_values.rend(); ++it)
    if (it->first == key) return &it->second;
  return nullptr;
}

GcodeParseState stream_gcode_text(std::string_view text, GcodeSink& sink, const std::string& source,
                                  const GcodeParseState& start) {
  Prescan pre;
  for_each_line(text, [&](std::string_view l) { pre.line(l); });
  Parser parser(source, start, pre.facts, sink);
  size_t line_no = 0;
  for_each_line(text, [&](std::string_view l) { parser.line(l, ++line_no); });
  return parser.finish();
}

GcodeParseState stream_gcode_file(const std::filesystem::path& path, GcodeSink& sink) {
  Prescan pre;
  for_each_file_line(path, [&](std::string_view l) { pre.line(l); });
  Parser parser(path.string(), {}, pre.facts, sink);
  size_t line_no = 0;
  for_each_file_line(path, [&](std::string_view l) { parser.line(l, ++line_no); });
  return parser.finish();
}

ParsedGcode parse_gcode_text(std::string_view text, const std::string& source, const GcodeParseState& start) {
  CollectSink sink;
  // Room for every line's move up front: relocating a growing vector dominated the parse time.
  sink.out.moves.reserve(static_cast<size_t>(std::count(text.begin(), text.end(), '\n')) + 1);
  sink.out.end_state = stream_gcode_text(text, sink, source, start);
  return std::move(sink.out);
}

ParsedGcode parse_gcode(std::istream& in, const std::string& source) {
  std::string text;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    text.append(buf, static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) throw Error(ErrorKind::Io, source + ": read error; check the file or stream");
  return parse_gcode_text(text, source);
}

ParsedGcode parse_gcode_file(const std::filesystem::path& path) {
  std::ifstream f = open_gcode(path);
  std::string text;
  f.seekg(0, std::ios::end);
  const auto size = f.tellg();
  if (size > 0) {
    text.resize(static_cast<size_t>(size));
    f.seekg(0, std::ios::beg);
    f.read(text.data(), size);
    text.resize(static_cast<size_t>(f.gcount()));
  }
  if (f.bad()) throw Error(ErrorKind::Io, "read error on '" + path.string() + "'; check the file");
  return parse_gcode_text(text, path.string());
}

}  // namespace curvy

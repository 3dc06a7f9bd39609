#include "curvy/inject/replace.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "curvy/gcode/reader.hpp"
#include "curvy/inject/detail/gcode_lines.hpp"
#include "curvy/inject/inject.hpp"

namespace curvy {

namespace {

using namespace inject_detail;

/// The machine after a move or a line the reader gives no move for.
struct State {
  size_t line = 0;  ///< 1-based
  Vec3d pos;
  double e = 0;
  bool absolute_e = true;
  double feed = 0;
  bool retracted = false;
};

/// Every move's state, in line order.
class States : public GcodeSink {
 public:
  std::vector<State> after;
  std::map<std::string, std::string> config;
  void move(const GcodeMove& m) override {
    State s = after.empty() ? State{} : after.back();
    s.line = m.line;
    s.pos = m.to;
    s.e = m.e_register;
    s.absolute_e = m.absolute_e;
    s.feed = m.feed_mm_s;
    const bool xy = m.from.x != m.to.x || m.from.y != m.to.y;
    if (!xy && m.from.z == m.to.z) {
      if (m.e < 0) s.retracted = true;
      else if (m.e > 0) s.retracted = false;
    } else if (m.extrudes()) {
      s.retracted = false;
    }
    after.push_back(s);
  }
  void key_value(std::string_view k, std::string_view v) override { config[std::string(k)] = std::string(v); }
};

bool is_motion(std::string_view l) {
  l = trim_left(l);
  if (l.size() < 2 || (l[0] != 'G' && l[0] != 'g')) return false;
  size_t n = 1;
  while (n < l.size() && std::isdigit(static_cast<unsigned char>(l[n]))) ++n;
  const std::string_view code = l.substr(1, n - 1);
  if (n < l.size() && l[n] != ' ' && l[n] != '\t' && l[n] != ';') return false;
  return code == "0" || code == "1" || code == "2" || code == "3" || code == "00" || code == "01" ||
         code == "10" || code == "11" || code == "92";
}

std::string num(double v, int decimals) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  std::string s(b);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s == "-0" ? "0" : s;
}

}  // namespace

RemovedSupport remove_their_support(std::string_view text, const std::string& source) {
  RemovedSupport r;
  std::vector<size_t> starts;
  for (size_t a = 0; a < text.size();) {
    const size_t nl = text.find('\n', a);
    starts.push_back(a);
    a = nl == std::string_view::npos ? text.size() : nl + 1;
  }
  starts.push_back(text.size());
  const size_t n = starts.size() - 1;
  auto line = [&](size_t i) {
    std::string_view l = text.substr(starts[i], starts[i + 1] - starts[i]);
    while (!l.empty() && (l.back() == '\n' || l.back() == '\r')) l.remove_suffix(1);
    return l;
  };
  // Sections [first, end) of support features (0-based lines).
  std::vector<std::pair<size_t, size_t>> sections;
  for (size_t i = 0; i < n; ++i) {
    if (!is_type_line(line(i)) || !is_support_feature(line(i))) continue;
    size_t e = i + 1;
    while (e < n && !(is_type_line(line(e)) && !is_support_feature(line(e)))) ++e;
    sections.push_back({i, e});
    i = e - 1;
  }
  if (sections.empty()) {
    r.text = std::string(text);
    return r;
  }
  States st;
  stream_gcode_text(text, st, source);
  // The machine before 0-based line i, with G10/G11 and feed-only lines since the last move.
  auto state_before = [&](size_t i) {
    auto it = std::lower_bound(st.after.begin(), st.after.end(), i + 1,
                               [](const State& s, size_t l) { return s.line < l; });
    State s = it == st.after.begin() ? State{} : *(it - 1);
    for (size_t k = s.line; k < i; ++k) {  // s.line is 1-based: line k is the one after it
      const std::string_view l = line(k);
      double e = 0;
      if (const int fw = firmware_retraction(l)) s.retracted = fw == 1;
      else if (const double f = feed_only(l); f > 0) s.feed = f;
      else if (g92_e(l, e)) s.e = e;
    }
    return s;
  };
  bool firmware = false;
  for (size_t i = 0; i < n && !firmware; ++i) firmware = firmware_retraction(line(i)) != 0;
  auto config = [&](const char* key, double fallback) {
    const auto it = st.config.find(key);
    if (it == st.config.end()) return fallback;
    const double v = std::strtod(it->second.c_str(), nullptr);
    return std::isfinite(v) && v > 0 ? v : fallback;
  };
  const double retract = config("retract_length", 0.8), retract_f = 60 * config("retract_speed", 35);
  const double travel_f = 60 * config("travel_speed", 150);

  r.text.reserve(text.size());
  size_t copied = 0;
  for (const auto& [a, e] : sections) {
    r.text.append(text.substr(starts[copied], starts[a] - starts[copied]));
    const State s0 = state_before(a), s1 = state_before(e);
    for (size_t i = a; i < e; ++i) {  // keep what is not a move of the support
      const std::string_view l = line(i);
      const bool drop = i == a || is_motion(l) || starts_with(l, ";WIDTH:");
      if (drop) {
        ++r.lines;
        continue;
      }
      r.text.append(text.substr(starts[i], starts[i + 1] - starts[i]));
    }
    // Where the section left the machine.
    std::string b = std::string(kInjectBegin) + " (their support removed, lines " + std::to_string(a + 1) + "-" +
                    std::to_string(e) + ")\n";
    double e_reg = s0.e;
    auto e_move = [&](double de) {
      if (firmware) {
        b += de < 0 ? "G10\n" : "G11\n";
        return;
      }
      e_reg += de;
      b += "G1 E" + num(s0.absolute_e ? e_reg : de, 5) + " F" + num(retract_f, 0) + "\n";
    };
    if (!s0.retracted && s1.retracted) e_move(-retract);
    if (s1.pos.x != s0.pos.x || s1.pos.y != s0.pos.y || s1.pos.z != s0.pos.z)
      b += "G0 X" + num(s1.pos.x, 3) + " Y" + num(s1.pos.y, 3) + " Z" + num(s1.pos.z, 3) + " F" + num(travel_f, 0) + "\n";
    if (s0.retracted && !s1.retracted) e_move(retract);
    if (s1.absolute_e) b += "G92 E" + num(s1.e, 5) + "\n";
    if (s1.feed > 0) b += "G1 F" + num(std::round(s1.feed * 60), 0) + "\n";
    b += std::string(kInjectEnd) + "\n";
    r.text += b;
    copied = e;
    ++r.sections;
  }
  r.text.append(text.substr(starts[copied]));
  return r;
}

}  // namespace curvy

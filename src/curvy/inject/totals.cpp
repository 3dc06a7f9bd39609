#include "curvy/inject/totals.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "curvy/inject/inject.hpp"

namespace curvy {

namespace {


/// Decimals of the number at the start of `s` ("120.34" -> 2).
int decimals_of(std::string_view s) {
  const size_t dot = s.find('.');
  if (dot == std::string_view::npos) return 0;
  size_t n = 0;
  while (dot + 1 + n < s.size() && std::isdigit(static_cast<unsigned char>(s[dot + 1 + n]))) ++n;
  return int(n);
}

std::string fixed(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

/// `line` with the number that starts at `at` replaced by number + add (same decimals).
std::string add_to_number(std::string_view line, size_t at, double add, int min_decimals = 0) {
  const char* start = line.data() + at;
  char* end = nullptr;
  const double v = std::strtod(start, &end);
  if (end == start) return std::string(line);
  const size_t len = size_t(end - start);
  const int dec = std::max(min_decimals, decimals_of(line.substr(at, len)));
  return std::string(line.substr(0, at)) + fixed(v + add, dec) + std::string(line.substr(at + len));
}

size_t after_equals(std::string_view l) {
  size_t p = l.find('=');
  if (p == std::string_view::npos) return std::string_view::npos;
  ++p;
  while (p < l.size() && l[p] == ' ') ++p;
  return p;
}

/// An M73 line with P/R (and Q/S, silent mode) moved by the support printed before it.
std::string update_m73(std::string_view l, double total_s, double support_total_s, double before_s) {
  std::string out;
  size_t i = 0;
  // Parse the words once.
  double P = -1, R = -1, Q = -1, S = -1;
  for (size_t k = 0; k < l.size(); ++k) {
    if (l[k] == ';') break;
    if ((l[k] == 'P' || l[k] == 'R' || l[k] == 'Q' || l[k] == 'S') && k > 0 && l[k - 1] == ' ') {
      const double v = std::strtod(l.data() + k + 1, nullptr);
      (l[k] == 'P' ? P : l[k] == 'R' ? R : l[k] == 'Q' ? Q : S) = v;
    }
  }
  const double new_total = total_s + support_total_s;
  auto percent = [&](double remaining_min) {
    const double done = std::max(0.0, total_s - remaining_min * 60) + before_s;
    return new_total > 0 ? std::clamp(std::floor(100 * done / new_total + 1e-9), 0.0, 100.0) : 100.0;
  };
  auto minutes = [&](double remaining_min) {
    return std::round(std::max(0.0, remaining_min * 60 + support_total_s - before_s) / 60);
  };
  for (; i < l.size(); ++i) {
    const char c = l[i];
    if (c == ';') {
      out += l.substr(i);
      break;
    }
    if ((c == 'P' || c == 'R' || c == 'Q' || c == 'S') && i > 0 && l[i - 1] == ' ') {
      char* end = nullptr;
      std::strtod(l.data() + i + 1, &end);
      double v = 0;
      if (c == 'P') v = R >= 0 ? percent(R) : P;
      else if (c == 'Q') v = S >= 0 ? percent(S) : Q;
      else v = minutes(c == 'R' ? R : S);
      out += c;
      out += fixed(v, 0);
      i = size_t(end - l.data()) - 1;
      continue;
    }
    out += c;
  }
  return out;
}

}  // namespace

std::string prusa_duration(double seconds) {
  long s = std::lround(std::max(0.0, seconds));
  const long d = s / 86400, h = s / 3600 % 24, m = s / 60 % 60;
  s %= 60;
  char b[64];
  if (d > 0) std::snprintf(b, sizeof b, "%ldd %ldh %ldm %lds", d, h, m, s);
  else if (h > 0) std::snprintf(b, sizeof b, "%ldh %ldm %lds", h, m, s);
  else if (m > 0) std::snprintf(b, sizeof b, "%ldm %lds", m, s);
  else std::snprintf(b, sizeof b, "%lds", s);
  return b;
}

double parse_prusa_duration(std::string_view t) {
  double total = 0;
  bool any = false;
  size_t i = 0;
  while (i < t.size()) {
    while (i < t.size() && t[i] == ' ') ++i;
    if (i >= t.size()) break;
    char* end = nullptr;
    const std::string part(t.substr(i, std::min<size_t>(32, t.size() - i)));
    const double v = std::strtod(part.c_str(), &end);
    if (end == part.c_str()) return -1;
    const size_t used = size_t(end - part.c_str());
    if (i + used >= t.size()) return -1;
    const char u = t[i + used];
    total += v * (u == 'd' ? 86400 : u == 'h' ? 3600 : u == 'm' ? 60 : u == 's' ? 1 : -1e18);
    if (total < 0) return -1;
    any = true;
    i += used + 1;
  }
  return any ? total : -1;
}

double their_print_time_s(const TheirGcode& g) {
  double m73 = 0;
  for (const TotalsLine& t : g.totals) {
    const std::string_view l = g.line(t.line);
    if (t.kind == TotalsKind::PrusaTime && l.find("(normal mode)") != std::string_view::npos) {
      const size_t p = after_equals(l);
      if (p != std::string_view::npos) {
        const double s = parse_prusa_duration(l.substr(p));
        if (s >= 0) return s;
      }
    } else if (t.kind == TotalsKind::CuraTime) {
      const double s = std::strtod(std::string(l.substr(6)).c_str(), nullptr);
      if (s > 0) return s;
    } else if (t.kind == TotalsKind::M73 && m73 == 0) {
      const size_t r = l.find(" R");
      if (r != std::string_view::npos) m73 = 60 * std::strtod(std::string(l.substr(r + 2, 16)).c_str(), nullptr);
    }
  }
  return m73;
}

void splice_blocks(const TheirGcode& g, const std::vector<InsertedBlock>& blocks, const TotalsUpdate& u,
                   std::string& out) {
  double support_s = 0, support_mm = 0;
  size_t extra = 0;
  for (const InsertedBlock& b : blocks) {
    support_s += b.time_s;
    support_mm += b.filament_mm;
    extra += b.text.size();
  }
  const double cm3 = support_mm * kPi * u.filament_diameter_mm * u.filament_diameter_mm / 4 / 1000;
  const double grams = cm3 * u.filament_density_g_cm3;
  const double total_s = their_print_time_s(g);
  out.clear();
  out.reserve(g.text.size() + extra + 4096);
  size_t copied = 0;  // lines [0, copied) are out
  size_t bi = 0, ti = 0;
  double before_s = 0;  // support time inserted so far
  auto copy_to = [&](size_t line) {
    if (line > copied) out.append(g.text, g.line_starts[copied], g.line_starts[line] - g.line_starts[copied]);
    copied = std::max(copied, line);
  };
  while (bi < blocks.size() || ti < g.totals.size()) {
    const size_t bl = bi < blocks.size() ? blocks[bi].line : SIZE_MAX;
    const size_t tl = ti < g.totals.size() ? g.totals[ti].line : SIZE_MAX;
    if (bl <= tl) {  // a block goes before line bl (and before a totals line there)
      copy_to(bl);
      out += blocks[bi].text;
      before_s += blocks[bi].time_s;
      ++bi;
      continue;
    }
    copy_to(tl);
    const std::string_view l = g.line(tl);
    const std::string_view nl = std::string_view(g.text).substr(g.line_starts[tl] + l.size(),
                                                                 g.line_starts[tl + 1] - g.line_starts[tl] - l.size());
    std::string nw;
    const size_t eq = after_equals(l);
    switch (g.totals[ti].kind) {
      case TotalsKind::PrusaFilamentMm: nw = eq == std::string_view::npos ? std::string(l) : add_to_number(l, eq, support_mm); break;
      case TotalsKind::PrusaFilamentCm3: nw = eq == std::string_view::npos ? std::string(l) : add_to_number(l, eq, cm3); break;
      case TotalsKind::PrusaFilamentG: nw = eq == std::string_view::npos ? std::string(l) : add_to_number(l, eq, grams); break;
      case TotalsKind::PrusaTime: {
        const double t = eq == std::string_view::npos ? -1 : parse_prusa_duration(l.substr(eq));
        nw = t < 0 ? std::string(l) : std::string(l.substr(0, eq)) + prusa_duration(t + support_s);
        break;
      }
      case TotalsKind::M73: nw = update_m73(l, total_s, support_s, before_s); break;
      case TotalsKind::CuraTime: nw = add_to_number(l, 6, std::round(support_s)); break;
      case TotalsKind::CuraFilamentM: nw = add_to_number(l, 15 + (l.size() > 15 && l[15] == ' '), support_mm / 1000, 5); break;
      case TotalsKind::CuraTimeElapsed: nw = add_to_number(l, 14, before_s, 6); break;
    }
    out += nw;
    out += nl;
    copied = tl + 1;
    ++ti;
  }
  copy_to(g.line_count());
  if (!blocks.empty()) {
    if (!out.empty() && out.back() != '\n') out += '\n';
    char note[400];
    std::snprintf(note, sizeof note,
                  "%s (note)\n; Curvy supports added on %zu layers: %.2f mm of filament (%.3f cm3), about %s of "
                  "printing; the filament, time and progress (M73) figures above include them\n%s\n",
                  kInjectBegin, blocks.size(), support_mm, cm3, prusa_duration(support_s).c_str(), kInjectEnd);
    out += note;
  }
}

}  // namespace curvy

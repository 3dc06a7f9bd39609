#pragma once
// Private helpers shared by the mesh readers: whole-file input, error
// messages that name the file and the place, and a fast text scanner.
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>

#include "curvy/core/error.hpp"

namespace curvy::io_detail {

/// Reads the whole file into memory. Throws Error(Io) naming the path.
std::string read_whole_file(const std::filesystem::path& path);

/// Throws Error(BadInput): "<file>: <where>: <what>; <hint>".
[[noreturn]] void fail(const std::filesystem::path& path, const std::string& where,
                       const std::string& what, const std::string& hint);

/// Throws Error(BadInput) when a reader is about to store more than `limit`
/// triangles (0: no limit), naming the file, `where` and how to raise the limit.
void check_triangle_limit(const std::filesystem::path& path, const std::string& where, uint64_t triangles,
                          size_t limit);

/// "line N" for text formats.
inline std::string at_line(size_t line) { return "line " + std::to_string(line); }
/// "byte N" for binary formats.
inline std::string at_byte(size_t offset) { return "byte " + std::to_string(offset); }

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// A cursor over one line of text (no newline inside).
struct LineScanner {
  const char* p;
  const char* end;

  void skip_space() {
    while (p < end && is_space(*p)) ++p;
  }
  bool at_end() {
    skip_space();
    return p >= end;
  }
  /// Next whitespace-separated token (empty at end of line).
  std::string_view token() {
    skip_space();
    const char* b = p;
    while (p < end && !is_space(*p)) ++p;
    return {b, size_t(p - b)};
  }
  /// Parses a floating-point number; false when the next token is not one.
  bool number(double& out) {
    skip_space();
    const char* b = p;
    if (b < end && *b == '+') ++b;
    const auto r = std::from_chars(b, end, out);
    if (r.ec == std::errc::result_out_of_range) {
      // Denormal or huge literals: from_chars reports range errors; the
      // value is still unusable as a coordinate only when it overflowed.
      while (p < end && !is_space(*p)) ++p;
      out = std::strtod(std::string(b, size_t(p - b)).c_str(), nullptr);
      return true;
    }
    if (r.ec != std::errc() || (r.ptr < end && !is_space(*r.ptr))) return false;
    p = r.ptr;
    return true;
  }
};

/// Splits a buffer into lines, tracking the 1-based line number.
struct LineReader {
  const char* p;
  const char* end;
  size_t line = 0;

  explicit LineReader(std::string_view text) : p(text.data()), end(text.data() + text.size()) {}
  bool next(LineScanner& out) {
    if (p >= end) return false;
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', size_t(end - p)));
    const char* e = nl ? nl : end;
    out = {p, e};
    p = nl ? nl + 1 : end;
    ++line;
    return true;
  }
};

/// Case-insensitive prefix test (for "solid", keywords).
bool starts_with_nocase(std::string_view s, std::string_view prefix);

}  // namespace curvy::io_detail

// libFuzzer target for the G-code reader and what `curvy analyze` does with it.
#include <string_view>

#include "curvy/analysis/support_analysis.hpp"
#include "curvy/gcode/reader.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const curvy::ParsedGcode g =
        curvy::parse_gcode_text(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.gcode");
    if (g.moves.size() < 20000) curvy::analyze_supports(g);  // the analysis is linear-ish, not free
  } catch (const curvy::Error&) {
  }
  return 0;
}

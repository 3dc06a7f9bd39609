// libFuzzer target for the G-code reader and what `curvy analyze` does with it: the
// in-memory parse and analysis, and the streamed one (layer by layer), which must agree.
#include <string_view>

#include "curvy/analysis/support_analysis.hpp"
#include "curvy/gcode/reader.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const curvy::ParsedGcode g = curvy::parse_gcode_text(text, "fuzz.gcode");
    if (g.moves.size() >= 20000) return 0;  // arcs: one line can make 1000 moves; keep one input's work bounded
    // Fewer spacing samples a layer than the default 2^18 (the same code, a smaller bound):
    // an arc of radius 1e94 mm is 1000 chords of 1e92 mm, which one input must not spend seconds on.
    curvy::SupportAnalysisOptions opt;
    opt.spacing_max_samples_per_layer = 4096;
    const curvy::SupportAnalysis whole = curvy::analyze_supports(g, opt);
    size_t moves = 0;
    const curvy::SupportAnalysis streamed = curvy::analyze_gcode_text(text, opt, "", &moves);
    // The same file read twice: any difference is a finding.
    if (moves != g.moves.size() || whole.layers != streamed.layers || whole.support_layers != streamed.support_layers ||
        whole.total.spans.spans.count != streamed.total.spans.spans.count ||
        whole.total.angles.count != streamed.total.angles.count ||
        whole.total.spacing.count != streamed.total.spacing.count)
      __builtin_trap();
  } catch (const curvy::Error&) {
  }
  return 0;
}

#pragma once
// The splice: their lines copied as they are, the support blocks put in before their
// lines, and the lines holding totals rewritten with the support added: PrusaSlicer's
// `; filament used [mm|cm3|g] =` and `; estimated printing time (...) =`, M73 P/R (Q/S)
// progress, CuraEngine's ;TIME:, ;Filament used: and ;TIME_ELAPSED:. A note at the end
// (a marked block) says what was added.
#include <string>
#include <vector>

#include "curvy/inject/their_gcode.hpp"

namespace curvy {

/// One block to insert before line `line` (0-based) of their file.
struct InsertedBlock {
  size_t line = 0;
  std::string text;
  double filament_mm = 0;
  double time_s = 0;
};

struct TotalsUpdate {
  double filament_diameter_mm = 1.75;
  double filament_density_g_cm3 = 1.24;
};

/// Their own estimate of the print time in seconds (PrusaSlicer's normal mode comment,
/// Cura's ;TIME:, else the first M73 R); 0 when the file has none.
double their_print_time_s(const TheirGcode& g);

/// "1d 2h 3m 4s" as PrusaSlicer writes durations (leading zero units left out).
std::string prusa_duration(double seconds);
/// Seconds of a PrusaSlicer duration ("2h 3m 4s"); negative when it is not one.
double parse_prusa_duration(std::string_view text);

/// Writes their file with `blocks` (ascending by line) spliced in and the totals updated.
void splice_blocks(const TheirGcode& g, const std::vector<InsertedBlock>& blocks, const TotalsUpdate& u,
                   std::string& out);

}  // namespace curvy

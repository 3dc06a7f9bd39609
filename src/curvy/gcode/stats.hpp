#pragma once
// Statistics of G-code moves: filament, per-feature lengths, retractions,
// travel and print time. The writer and the reader share this one definition,
// so what the writer reports is what a reader finds in its output.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "curvy/gcode/estimate.hpp"
#include "curvy/gcode/reader.hpp"
#include "curvy/gcode/writer.hpp"

namespace curvy {

/// The moves as the estimator sees them (XYZ displacement, E, feed).
std::vector<TimedMove> timed_moves(const std::vector<GcodeMove>& moves);

/// Totals over `moves`: filament mm is the highest running net sum of E, so
/// retract/unretract pairs cancel and a final retraction that is never undone
/// gives nothing back (as PrusaSlicer and CuraEngine report it); cm3 and g
/// from the filament diameter and density; per-type
/// totals count moves that extrude while moving in XY; a retraction is a move
/// with E < 0 that follows one with E >= 0; travel is the XY length of moves
/// that do not extrude; `layers` is passed through.
GcodeStats stats_from_moves(const std::vector<GcodeMove>& moves, size_t layers,
                            double filament_diameter_mm = 1.75, double density_g_cm3 = 1.24,
                            const KinematicLimits& lim = {});

/// A move as the writer records it: like GcodeMove, but the feature type is an
/// index into a table of names (no string per move).
struct CompactMove {
  Vec3d from, to;
  double e = 0;          ///< mm, relative
  double feed_mm_s = 0;
  std::uint32_t type = 0;  ///< index into the type name table
};

/// stats_from_moves for compact moves (the same definitions; `type_names[m.type]`
/// is the move's feature type).
GcodeStats stats_from_moves(const std::vector<CompactMove>& moves, const std::vector<std::string>& type_names,
                            size_t layers, double filament_diameter_mm = 1.75, double density_g_cm3 = 1.24,
                            const KinematicLimits& lim = {});

/// stats_from_moves for compact moves fed a piece at a time, so that a writer
/// need not keep them all: the same sums in the same order, so the same figures
/// to the last bit. It holds only the moves since the last one that ends the
/// estimator's chain (ends_chain).
class CompactMoveStats {
 public:
  CompactMoveStats(double filament_diameter_mm, double density_g_cm3, const KinematicLimits& lim);
  ~CompactMoveStats();
  CompactMoveStats(const CompactMoveStats&) = delete;
  CompactMoveStats& operator=(const CompactMoveStats&) = delete;
  /// The next moves, in order.
  void add(const CompactMove* moves, size_t n);
  /// The totals of every move added (`type_names[m.type]` is a move's feature type).
  GcodeStats finish(const std::vector<std::string>& type_names, size_t layers);

 private:
  struct State;
  std::unique_ptr<State> st_;
};

/// Updates `lim` by one machine-limits command of a file (M201 X/Y accelerations, M203 X/Y
/// feedrates, M204 P/S/T/R accelerations, M205 X/Y jerk), as Marlin applies them; other
/// commands leave it. Extruding moves then accelerate at min(M204 P, M201 X/Y), travels at
/// min(M204 T, M201 X/Y), retractions at M204 R.
void apply_machine_limits(const GcodeCommand& c, KinematicLimits& lim);
/// The limits `g` sets, starting from `lim` (in file order; the last of each wins).
KinematicLimits machine_limits_of(const ParsedGcode& g, KinematicLimits lim = {});

/// stats_from_moves over a parsed file; layers = parsed layer count.
GcodeStats stats_from_parsed(const ParsedGcode& g, double filament_diameter_mm = 1.75,
                             double density_g_cm3 = 1.24, const KinematicLimits& lim = {});

}  // namespace curvy

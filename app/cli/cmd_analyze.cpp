// curvy analyze OUT.gcode [--json]: printability figures of the supports in a G-code
// (ours, PrusaSlicer's or CuraEngine's): amounts, support inside the object, bridging
// spans, crossing angles, spacing.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "curvy/analysis/support_analysis.hpp"
#include "curvy/core/error.hpp"
#include "curvy/core/temp_file.hpp"
#include "curvy/core/timer.hpp"

namespace curvy::cli {

namespace {
struct AnalyzeArgs {
  std::string gcode;
  bool json = false, layers = false, quiet = false;
  SupportAnalysisOptions opt;
};

/// A scratch file for the per-layer rows: nameless (temp_file.hpp), so it can
/// neither be planted (a symlink in TMPDIR) nor outlive the process.
struct RowsFile {
  int fd;
  FdOStream out;
  RowsFile() : fd(open_scratch_file()), out(fd) {}
  ~RowsFile() { ::close(fd); }
  RowsFile(const RowsFile&) = delete;
  RowsFile& operator=(const RowsFile&) = delete;
  void check() const {
    if (!out)
      throw Error(ErrorKind::Io, std::string("cannot write the per-layer rows to a temporary file: ") +
                                     std::strerror(out.error() ? out.error() : EIO) + "; check TMPDIR and its free space");
  }
};

int run_analyze(const AnalyzeArgs& a) {
  OutputSet io;  // no outputs, but the same input checks as every command
  io.add_input(a.gcode, "the G-code file");
  // Streamed layer by layer: memory follows the largest layer, not the file. The rows
  // per layer go to a scratch file as they come and are copied out at the end.
  SupportAnalysisOptions opt = a.opt;
  opt.keep_per_layer = false;
  std::unique_ptr<RowsFile> rows;
  if (a.json || a.layers) {
    rows = std::make_unique<RowsFile>();
    opt.on_layer = [&](const SupportLayerFigures& f) {
      if (a.json) rows->out << support_layer_json(f, opt) << '\0';
      else rows->out << support_layer_table_row(f);
      rows->check();
    };
  }
  size_t moves = 0;
  const SupportAnalysis r = analyze_gcode_file(a.gcode, opt, a.gcode, &moves);
  if (moves == 0)  // a mesh, an image, random bytes: not an empty print
    throw Error(ErrorKind::BadInput, "'" + a.gcode + "' is not G-code: it has no G0/G1 moves");
  if (rows) {
    rows->out.flush();
    rows->check();
    if (::lseek(rows->fd, 0, SEEK_SET) != 0) throw Error(ErrorKind::Io, "cannot read back the per-layer rows");
    FdIStream in(rows->fd);
    if (a.json) {
      write_support_analysis_json(std::cout, r, in);
    } else {
      std::cout << support_analysis_table(r, false);
      if (in.peek() != std::istream::traits_type::eof()) std::cout << "\n" << support_layer_table_header() << in.rdbuf();
    }
    std::cout.flush();
  } else {
    std::fputs(support_analysis_table(r, false).c_str(), stdout);
  }
  if (!a.quiet && r.support_layers == 0) print_note(a.gcode + ": no support extrusions found");
  if (!a.quiet && r.layers_beyond_window)
    std::fprintf(stderr,
                 "curvy: %s: %zu object layers lie above more layers within the carry window (%.3g mm) than it "
                 "keeps (layers thinner than 0.007 mm); the lowest support layers were not measured for them\n",
                 printable(a.gcode).c_str(), r.layers_beyond_window, r.options.carry_window_mm);
  return 0;
}

}  // namespace

Command add_analyze_command(CLI::App& app) {
  auto a = std::make_shared<AnalyzeArgs>();
  auto* cmd = app.add_subcommand("analyze", "support figures of a G-code: spans, crossing angles, spacing, overlap");
  cmd->add_option("gcode", a->gcode, "G-code file (Curvy, PrusaSlicer or CuraEngine)")->required();
  cmd->add_flag("--json", a->json, "print a JSON document (totals and per-layer rows) instead of the table");
  cmd->add_flag("--layers", a->layers, "add one table row per support layer");
  cmd->add_option("--d-max", a->opt.d_max_mm, "span length counted as too long, mm")
      ->capture_default_str()
      ->check(FiniteNumber)
      ->check(CLI::PositiveNumber);
  cmd->add_option("--inside-tolerance", a->opt.inside_tolerance_mm, "overlap allowed before support is inside, mm")
      ->capture_default_str()
      ->check(FiniteNumber)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--contact-overlap", a->opt.contact_overlap_mm,
                  "how far a bead must overlap the one below (XY) to rest on it, mm")
      ->capture_default_str()
      ->check(FiniteNumber)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--carry-window", a->opt.carry_window_mm,
                  "how far below an object layer its carrying support layer may be, mm")
      ->capture_default_str()
      ->check(FiniteNumber)
      ->check(CLI::PositiveNumber);
  cmd->add_option("--filament-diameter", a->opt.paths.filament_diameter_mm,
                  "for widths from E when the file has no ;WIDTH: (0: from the file, else 1.75)")
      ->capture_default_str()
      ->check(FiniteNumber)
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("-q,--quiet", a->quiet, "no notes on stderr");
  return {cmd, [a] { return run_analyze(*a); }};
}

}  // namespace curvy::cli

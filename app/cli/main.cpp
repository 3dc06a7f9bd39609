// curvy: command-line front end. Arguments -> Settings -> pipeline; no
// algorithms here. Exit codes: 0 ok, 1 bad input or settings, 2 internal error.
#include <malloc.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "commands.hpp"
#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "curvy/core/temp_file.hpp"
#include "curvy/core/version.hpp"

namespace {
// Output lost on the way (a full disk, a closed pipe, a closed stdout) is a
// failed run: the last buffered bytes are only written, and so only fail, here.
bool finish_stdout() {
  std::cout.flush();
  const bool stream_ok = bool(std::cout);
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0 && !std::ferror(stdout);
  const int e = errno;
  if (stream_ok && flushed) return true;
  std::fprintf(stderr, "curvy: error: cannot write to standard output: %s\n",
               e ? std::strerror(e) : "the output was lost (closed, full disk or broken pipe)");
  return false;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace curvy::cli;
  CLI::App app{"Curvy: varying-density support structures for FFF printing (and the slicer around them)"};
  app.set_version_flag("--version", std::string("curvy ") + curvy::kVersion);
  app.require_subcommand(1);
  const std::vector<Command> commands = {
      add_slice_command(app),
      add_place_command(app),
      add_config_command(app),
      add_analyze_command(app),
      add_preview_command(app),
      add_orient_command(app),
      add_saliency_command(app),
      add_render_command(app),
      add_inject_command(app),
  };
  // The slicer's big buffers (a layer's fields and grids, the G-code text and its
  // moves, Clipper's edge tables) are made and freed over and over; above glibc's
  // mmap threshold each one is mapped afresh and faulted in page by page (4.5% of the
  // bunny's samples were the kernel's page faults). Keep freed memory in the process
  // and grow the heap in big steps instead (as curvy-studio does for Mesa). 32 MiB is
  // the largest threshold glibc accepts on 64-bit (mallopt returns 0 above it); setting
  // any of these also stops glibc's own adjusting of the threshold, so it is set too.
  // A few per cent on the bunny (2.71 -> 2.66 s median of 10 alternating runs).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  curvy::reserve_standard_fds();    // no file opened later becomes a closed stdout
  curvy::install_signal_cleanup();  // a signal while writing removes the temporary files
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // Echoes the argument at fault: escaped, like every message.
    std::fprintf(stderr, "%s", printable(CLI::FailureMessage::simple(&app, e)).c_str());
    return 1;
  }
  try {
    for (const auto& c : commands)
      if (c.app->parsed()) {
        const int code = c.run();
        return finish_stdout() ? code : 1;
      }
  } catch (const curvy::Error& e) {
    std::fprintf(stderr, "curvy: error: %s\n", printable(e.what()).c_str());
    return e.kind() == curvy::ErrorKind::Internal ? 2 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "curvy: internal error: %s\nplease report this with the command line and the model\n",
                 printable(e.what()).c_str());
    return 2;
  }
  return 0;
}

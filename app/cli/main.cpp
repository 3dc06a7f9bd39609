// curvy: command-line front end. Arguments -> Settings -> pipeline; no
// algorithms here. Exit codes: 0 ok, 1 bad input or settings, 2 internal error.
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

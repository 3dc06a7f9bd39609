#pragma once
// `curvy inject --replace`: their own support taken out before ours goes in. Each support
// feature section (from a support feature comment to the next feature comment of another
// kind) loses its moves (G0-G3, G10/G11, G92, ;WIDTH:); every other line in it stays (layer
// comments, fan and temperature codes). A marked block at its end puts the machine where the
// section left it: retraction as it was, a travel to its last position, the E register by
// G92 and its feed, so the lines after it run as before. strip_injected (inject.hpp)
// removes those blocks too.
#include <string>
#include <string_view>

namespace curvy {

struct RemovedSupport {
  std::string text;      ///< their file without their support
  size_t sections = 0;   ///< support sections taken out
  size_t lines = 0;      ///< lines removed
};

/// Their file `text` (named `source` in messages) without their support. Throws
/// Error(BadInput) as the G-code reader does on malformed lines.
RemovedSupport remove_their_support(std::string_view text, const std::string& source);

}  // namespace curvy

#include "curvy/toolpath/curvy/chains.hpp"

#include <cstdint>

namespace curvy::detail {

std::vector<std::vector<size_t>> chains_of(size_t n, const std::vector<long>& next_end) {
  std::vector<std::vector<size_t>> out;
  std::vector<uint8_t> done(n, 0);
  for (size_t start = 0; start < n; ++start) {
    if (done[start]) continue;
    // Walk back to one end of the chain: enter `line` by end `from`.
    size_t line = start, from = 2 * start;
    for (size_t guard = 0; next_end[from] >= 0 && guard <= n; ++guard) {
      const size_t other = size_t(next_end[from]);
      line = other / 2;
      from = other ^ 1;
    }
    std::vector<size_t> chain;
    size_t enter = from;
    while (true) {
      done[line] = 1;
      chain.push_back(enter);
      const size_t exit = enter ^ 1;
      if (next_end[exit] < 0) break;
      enter = size_t(next_end[exit]);
      line = enter / 2;
      if (done[line]) break;
    }
    out.push_back(std::move(chain));
  }
  return out;
}

}  // namespace curvy::detail

#include "base/assert.hpp"

#include <cstdio>
#include <cstdlib>

namespace wmsim {

void assertion_failed(const char* condition, const char* message, const char* file, int line) noexcept {
  std::fprintf(stderr, "wmsim: internal error: %s:%d: %s (%s)\n", file, line, message, condition);
  std::fflush(stderr);
  std::abort();
}

}  // namespace wmsim

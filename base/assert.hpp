#pragma once
// Internal invariants (Drake's DRAKE_ASSERT, Box2D's b2Assert): checked in Debug builds and in the
// sanitizer build (WMSIM_ASSERTS), compiled out of Release so hot paths pay nothing. A broken
// invariant is a bug of wmsim, never bad input: it prints where and aborts. Bad input is an
// InputError (base/errors.hpp), always checked.

#if !defined(NDEBUG) || defined(WMSIM_ASSERTS)
#define WMSIM_ASSERTS_ON 1
#else
#define WMSIM_ASSERTS_ON 0
#endif

namespace wmsim {
[[noreturn]] void assertion_failed(const char* condition, const char* message, const char* file, int line) noexcept;
}  // namespace wmsim

#if WMSIM_ASSERTS_ON
#define WMSIM_ASSERT(condition, message) \
  ((condition) ? static_cast<void>(0) : ::wmsim::assertion_failed(#condition, message, __FILE__, __LINE__))
#else
#define WMSIM_ASSERT(condition, message) static_cast<void>(0)
#endif

#pragma once
// Counts every allocation of the test program that includes it, so that a test can check that a
// hot loop allocates nothing once its storage is sized: read g_allocations before and after.
// Include it in exactly one source file of a test program (it replaces the global operator new).
// GCC takes the replaced operator new for malloc's and sees the frees that match it as
// mismatched, hence the pragma.
#include <atomic>
#include <cstdlib>
#include <new>

#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

// Counts every global allocation, to check that a hot loop allocates nothing. Include it in
// exactly one file of a test executable: it replaces the global operator new and delete.
#pragma once

#include <cstdlib>
#include <new>

inline long g_allocations = 0;

// Neither is inlined, or GCC pairs the inlined malloc()/free() with the other and warns.
[[gnu::noinline]] void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

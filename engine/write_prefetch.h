#pragma once
// Prefetch with intent to write: the line comes to this core exclusive, and the other
// core's copy is invalidated now rather than when the store retires. Threaded steps on two
// cores far apart (a line's round trip 420-480 ns) write in the advance the positions,
// velocities and spins the other core's pair loop has just read, and each such store
// waited for its own round trip; fetched for writing a few particles ahead they overlap
// (docs/performance.md, thirteenth round). x86: PREFETCHW where the CPU reports it (CPUID
// PRFCHW; a plain prefetch would bring the line shared, which does not help); elsewhere
// the compiler's write prefetch.
#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif

#include "engine/vec.h"

namespace shearlab::engine {

// Asked once (CPUID may trap to the hypervisor in a virtual machine).
inline bool write_prefetch_available() {
#if defined(__x86_64__) || defined(__i386__)
  static const bool available = [] {
    unsigned a = 0, b = 0, c = 0, d = 0;
    return __get_cpuid(0x80000001u, &a, &b, &c, &d) && (c & bit_PRFCHW) != 0;
  }();
  return available;
#else
  return true;
#endif
}

// Only where write_prefetch_available().
SHEARLAB_INLINE void prefetch_for_write(const void* p) {
#if defined(__x86_64__) || defined(__i386__)
  asm volatile("prefetchw %0" : : "m"(*static_cast<const char*>(p)));
#else
  __builtin_prefetch(p, 1);
#endif
}

}  // namespace shearlab::engine

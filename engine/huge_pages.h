#pragma once
// An allocator that puts large arrays on transparent huge pages (2 MiB) where the kernel
// offers them on request (THP mode "madvise", Debian's default): past the caches the pair
// loop reads particles by index all over arrays of tens of MB, which 4 KiB pages spread
// over more address translations than the TLB holds. Measured by wall clock only (this
// machine exposes no TLB counters): a few per cent at 200,000-320,000 particles
// (docs/performance.md, seventh round). Arrays under one huge page are allocated as
// usual; where the kernel has no huge pages the advice does nothing.
#include <cstddef>
#include <new>
#include <vector>

namespace shearlab::engine {

constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

// Allocates `bytes` aligned to a huge page and advises every whole huge page of it
// (the tail stays on small pages, so no more memory is faulted in than the array uses).
void* allocate_on_huge_pages(std::size_t bytes);
void free_from_huge_pages(void* p) noexcept;

template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePageBytes) {
      if constexpr (alignof(T) > __STDCPP_DEFAULT_NEW_ALIGNMENT__)
        return static_cast<T*>(::operator new(bytes, std::align_val_t{alignof(T)}));
      else
        return static_cast<T*>(::operator new(bytes));
    }
    return static_cast<T*>(allocate_on_huge_pages(bytes));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHugePageBytes) {
      if constexpr (alignof(T) > __STDCPP_DEFAULT_NEW_ALIGNMENT__)
        ::operator delete(p, std::align_val_t{alignof(T)});
      else
        ::operator delete(p);
    } else
      free_from_huge_pages(p);
  }
  friend bool operator==(const HugePageAllocator&, const HugePageAllocator&) { return true; }
};

template <class T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

// Heap bytes a vector holds (its capacity), whatever its allocator: the engine's
// memory_bytes() figures.
template <class T, class A>
std::size_t capacity_bytes(const std::vector<T, A>& v) {
  return v.capacity() * sizeof(T);
}

}  // namespace shearlab::engine

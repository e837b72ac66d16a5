// The allocator of the engine's large arrays (engine/huge_pages.h): arrays of a huge page
// or more start on a huge-page boundary (so that every whole 2 MiB of them can be backed
// by one page), smaller ones are ordinary allocations, and both hold what was put in.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>

#include "engine/huge_pages.h"
#include "engine/vec.h"

namespace shearlab::engine {
namespace {

std::uintptr_t address(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }

// The kernel's count of faults that wanted a huge page and got a small one.
std::uint64_t thp_fallbacks() {
  std::ifstream in("/proc/vmstat");
  std::string name;
  std::uint64_t value = 0;
  while (in >> name >> value)
    if (name == "thp_fault_fallback") return value;
  return 0;
}

TEST(HugePages, a_large_array_starts_on_a_huge_page_and_keeps_its_values) {
  HugePageVector<double> v(3 * kHugePageBytes / sizeof(double) + 17);
  EXPECT_EQ(address(v.data()) % kHugePageBytes, 0u);
  std::iota(v.begin(), v.end(), 0.0);
  v.resize(v.size() * 2, -1.0);  // regrows into a new large buffer: still aligned, values moved
  EXPECT_EQ(address(v.data()) % kHugePageBytes, 0u);
  EXPECT_EQ(v[12345], 12345.0);
  EXPECT_EQ(v.back(), -1.0);
}

TEST(HugePages, a_small_array_is_an_ordinary_allocation) {
  HugePageVector<Vec3> v(1000, Vec3(1, 2, 3));  // 24 kB
  EXPECT_EQ(v[999], Vec3(1, 2, 3));
  HugePageVector<Vec3> w = v;  // copies take the allocator along
  EXPECT_EQ(w, v);
}

// Elements aligned beyond what operator new gives (PairBody: 32 bytes, so that none spans
// two cache lines) keep their alignment in small arrays as in large ones.
TEST(HugePages, over_aligned_elements_keep_their_alignment) {
  struct alignas(32) Wide {
    double a[3];
  };
  for (std::size_t n : {std::size_t{1}, std::size_t{3}, std::size_t{1000}, kHugePageBytes / sizeof(Wide) + 5}) {
    HugePageVector<Wide> v(n);
    EXPECT_EQ(address(v.data()) % 32, 0u) << n;
    v.back().a[2] = 4.0;
    EXPECT_EQ(v.back().a[2], 4.0);
  }
}

// Where the kernel hands out transparent huge pages on request, a large array written
// through is backed by them (at least one whole huge page of it). Skipped where THP is off.
TEST(HugePages, a_large_array_is_backed_by_huge_pages_where_the_kernel_offers_them) {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string thp, line;
  if (!std::getline(mode, thp) || thp.find("[never]") != std::string::npos)
    GTEST_SKIP() << "transparent huge pages are off on this machine";
  const std::uint64_t fallbacks_before = thp_fallbacks();
  HugePageVector<double> v(8 * kHugePageBytes / sizeof(double), 1.0);
  const std::uintptr_t lo = address(v.data()), hi = lo + v.size() * sizeof(double);
  std::ifstream smaps("/proc/self/smaps");
  std::uintptr_t start = 0, end = 0;
  std::size_t huge_kb = 0;
  while (std::getline(smaps, line)) {
    std::istringstream in(line);
    std::string first;
    in >> first;
    const auto dash = first.find('-');
    if (dash != std::string::npos && first.find(':') == std::string::npos) {
      start = std::stoull(first.substr(0, dash), nullptr, 16);
      end = std::stoull(first.substr(dash + 1), nullptr, 16);
    } else if (first == "AnonHugePages:" && start < hi && end > lo) {
      std::size_t kb = 0;
      in >> kb;
      huge_kb += kb;
    }
  }
  // Asked for but refused (no free huge page just then): the kernel counts a fallback.
  if (huge_kb == 0 && thp_fallbacks() > fallbacks_before)
    GTEST_SKIP() << "the kernel had no free huge page to give";
  EXPECT_GE(huge_kb * 1024, kHugePageBytes);
}

}  // namespace
}  // namespace shearlab::engine

// How threaded runs cut the pair loop (engine/thread_ranges.h) and that the cut changes
// no bit: forces, torques and every energy sum are those of one thread.
#include <gtest/gtest.h>


#include "engine/neighbors.h"
#include "engine/thread_ranges.h"
#include "tests/engine/dense_packing.h"
#include "tests/engine/identical_states.h"

namespace shearlab::engine {
namespace {

// A list of pairs over n particles: i with i+1 .. i+span (wrapping off the end dropped).
PairList chain(std::size_t n, std::size_t span) {
  PairList l;
  l.first_offset.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j <= i + span && j < n; ++j) {
      l.first.push_back(static_cast<std::uint32_t>(i));
      l.second.push_back(static_cast<std::uint32_t>(j));
    }
    l.first_offset[i + 1] = static_cast<std::uint32_t>(l.first.size());
  }
  l.state.assign(l.first.size(), kTouching);
  return l;
}

TEST(ThreadRanges, ranges_are_whole_blocks_and_list_exactly_the_crossing_pairs) {
  const std::size_t n = 10 * kParticleBlock + 17;
  const PairList l = chain(n, 200);  // spans beyond a block: pairs cross one or two ranges
  ThreadRanges tr;
  build_thread_ranges(n, l, 4, tr);
  ASSERT_EQ(tr.ranges(), 4u);
  EXPECT_EQ(tr.begin.front(), 0u);
  EXPECT_EQ(tr.begin.back(), n);
  for (std::size_t r = 0; r + 1 < tr.begin.size(); ++r) {
    EXPECT_EQ(tr.begin[r] % kParticleBlock, 0u);
    EXPECT_LT(tr.begin[r], tr.begin[r + 1]);
  }
  auto range_of = [&](std::uint32_t i) {
    std::size_t r = 0;
    while (tr.begin[r + 1] <= i) ++r;
    return r;
  };
  std::vector<std::uint32_t> expected;
  for (std::uint32_t k = 0; k < l.size(); ++k)
    if (range_of(l.second[k]) != range_of(l.first[k])) expected.push_back(k);
  EXPECT_EQ(tr.crossing, expected);
  ASSERT_FALSE(expected.empty());
  for (std::size_t r = 0; r < tr.ranges(); ++r) {
    for (std::uint32_t q = tr.crossing_offset[r]; q < tr.crossing_offset[r + 1]; ++q)
      EXPECT_EQ(range_of(l.first[tr.crossing[q]]), r);
    // What range r receives: every crossing pair whose second is in r, in ascending order.
    std::vector<std::uint32_t> in;
    for (std::uint32_t q = 0; q < tr.crossing.size(); ++q)
      if (range_of(l.second[tr.crossing[q]]) == r) in.push_back(q);
    const std::vector<std::uint32_t> got(tr.incoming.begin() + tr.incoming_offset[r],
                                         tr.incoming.begin() + tr.incoming_offset[r + 1]);
    EXPECT_EQ(got, in) << "range " << r;
  }
  EXPECT_EQ(tr.load.size(), tr.crossing.size());
}

TEST(ThreadRanges, the_cut_balances_pairs_not_particles) {
  // The first quarter of the particles has ten times the pairs of the rest: two ranges by
  // particle count would leave the first with most of the work.
  const std::size_t n = 16 * kParticleBlock;
  PairList l;
  l.first_offset.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t span = i < n / 4 ? 20 : 2;
    for (std::size_t j = i + 1; j <= i + span && j < n; ++j) {
      l.first.push_back(static_cast<std::uint32_t>(i));
      l.second.push_back(static_cast<std::uint32_t>(j));
    }
    l.first_offset[i + 1] = static_cast<std::uint32_t>(l.first.size());
  }
  l.state.assign(l.first.size(), kTouching);
  ThreadRanges tr;
  build_thread_ranges(n, l, 2, tr);
  ASSERT_EQ(tr.ranges(), 2u);
  const std::uint32_t cut = tr.begin[1];
  EXPECT_LT(cut, n / 2);
  // Each range's own pairs (both bodies in it) within one block's worth of pairs of the
  // other's: the cut is as even as whole blocks allow.
  std::size_t own0 = 0, own1 = 0;
  for (std::size_t k = 0; k < l.size(); ++k) {
    if (l.second[k] < cut) ++own0;
    if (l.first[k] >= cut) ++own1;
  }
  EXPECT_LT(std::max(own0, own1) - std::min(own0, own1), 20u * kParticleBlock) << own0 << " / " << own1;
}

TEST(ThreadRanges, the_cut_weighs_a_touching_pair_above_one_apart) {
  // The same pairs per particle everywhere, touching in the first half and apart in the
  // second: a pair found apart is screened only now and then (contacts.h), so the first
  // half holds most of the work (1 against 0.2 a pair: even at 0.3 n; a cut by pair
  // count would be at n / 2).
  const std::size_t n = 32 * kParticleBlock;
  PairList l = chain(n, 2);
  for (std::size_t k = 0; k < l.size(); ++k) l.state[k] = l.first[k] < n / 2 ? kTouching : 0;
  ThreadRanges tr;
  build_thread_ranges(n, l, 2, tr);
  ASSERT_EQ(tr.ranges(), 2u);
  EXPECT_GT(tr.begin[1], n / 4);
  EXPECT_LT(tr.begin[1], 3 * n / 8);
}

TEST(ThreadRanges, fewer_blocks_than_threads_give_one_range_per_block) {
  const PairList l = chain(2 * kParticleBlock, 3);
  ThreadRanges tr;
  build_thread_ranges(2 * kParticleBlock, l, 8, tr);
  EXPECT_EQ(tr.ranges(), 2u);
}


TEST(Determinism, three_ranges_with_crossing_pairs_give_the_one_thread_bits) {
  // 1,000 spheres in random order: about half the pairs of a range cross into another,
  // every one of them computed ahead and added at its place.
  const Simulation a = test::sheared_dense_packing(1000, 1, 1500);
  const Simulation b = test::sheared_dense_packing(1000, 3, 1500);
  ASSERT_GT(a.neighbor_builds(), 1u);
  test::expect_identical_states(a, b);
}

}  // namespace
}  // namespace shearlab::engine

#include "engine/thread_ranges.h"

#include <algorithm>

namespace shearlab::engine {

namespace {
template <class T>
std::size_t bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
template <class T>
void release(std::vector<T>& v) {
  v.clear();
  v.shrink_to_fit();
}
}  // namespace

std::size_t ThreadRanges::memory_bytes() const {
  return bytes(begin) + bytes(crossing) + bytes(crossing_offset) + bytes(incoming_offset) + bytes(incoming) +
         bytes(load) + bytes(deferred) + bytes(deferred_count) + bytes(by_second_offset) + bytes(by_second_first) + bytes(by_second_work_after) +
         bytes(work_before);
}

void ThreadRanges::clear() {
  release(begin);
  release(crossing);
  release(crossing_offset);
  release(incoming_offset);
  release(incoming);
  release(load);
  release(deferred);
  release(deferred_count);
  release(by_second_offset);
  release(by_second_first);
  release(by_second_work_after);
  release(work_before);
}

namespace {
// Work of the pairs of block `second_block` (by second body) whose first body is at or
// after `from`.
double work_from(const ThreadRanges& t, std::size_t second_block, std::uint32_t from) {
  const auto b = t.by_second_first.begin() + t.by_second_offset[second_block];
  const auto e = t.by_second_first.begin() + t.by_second_offset[second_block + 1];
  const auto at = std::lower_bound(b, e, from);
  return at == e ? 0.0 : t.by_second_work_after[static_cast<std::size_t>(at - t.by_second_first.begin())];
}

// A range's work in pair units: its own pairs (both bodies in it) at full cost, and the
// pairs it owns that cross out of it at kCrossingCost (computed by all threads before,
// but walked again in the range's loop to add their loads in order). Measured with the
// bench's 5,000 spheres, 2 threads: the first range, which owns the crossing pairs, took
// 10-15 % longer than the second when cut by own pairs alone, and as much less when cut
// by all the pairs it owns.
// Re-measured once the screening skipped pairs found apart (2 threads, the same bench):
// with every pair at 1, the second range took 40 % longer than the first; kApartWork
// = 0.2 and kCrossingWork = 0.5 leave them within a few per cent.
constexpr double kCrossingWork = 0.5;
constexpr double kApartWork = 0.2;

// Greedy cut: each range takes blocks while its work stays within `limit` (at least one
// block). Returns the number of ranges; writes their first blocks if `firsts`.
std::size_t greedy_cut(const ThreadRanges& t, const PairList& pairs, std::size_t n, std::size_t blocks,
                       double limit, std::vector<std::uint32_t>* firsts) {
  std::size_t count = 0;
  for (std::size_t b = 0; b < blocks;) {
    if (firsts) firsts->push_back(static_cast<std::uint32_t>(b));
    ++count;
    const std::uint32_t from = static_cast<std::uint32_t>(b * kParticleBlock);
    double own = 0.0;
    std::size_t e = b;
    for (; e < blocks; ++e) {
      const double add = work_from(t, e, from);
      const double owned = static_cast<double>(t.work_before[pairs.first_offset[std::min(n, (e + 1) * kParticleBlock)]]) -
                           static_cast<double>(t.work_before[pairs.first_offset[from]]);
      const double work = own + add + kCrossingWork * (owned - own - add);
      if (e > b && work > limit) break;
      own += add;
    }
    b = e;
  }
  return count;
}
}  // namespace

void build_thread_ranges(std::size_t n, const PairList& pairs, int threads, ThreadRanges& out) {
  const std::size_t blocks = (n + kParticleBlock - 1) / kParticleBlock;
  const std::size_t wanted = std::max<std::size_t>(1, std::min<std::size_t>(threads > 1 ? threads : 1, blocks));
  out.begin.clear();
  if (wanted == 1) {
    out.begin.push_back(0);
  } else {
    // The pairs bucketed by the block of their second body (first bodies ascending, as the
    // list is sorted by first).
    out.by_second_offset.assign(blocks + 1, 0);
    for (std::uint32_t k = 0; k < pairs.size(); ++k) ++out.by_second_offset[pairs.second[k] / kParticleBlock + 1];
    for (std::size_t b = 0; b < blocks; ++b) out.by_second_offset[b + 1] += out.by_second_offset[b];
    auto work = [&](std::uint32_t k) { return (pairs.state[k] & kTouching) ? 1.0f : static_cast<float>(kApartWork); };
    out.by_second_first.resize(pairs.size());
    out.by_second_work_after.resize(pairs.size());
    out.begin.assign(out.by_second_offset.begin(), out.by_second_offset.end() - 1);  // fill cursors
    for (std::uint32_t k = 0; k < pairs.size(); ++k) {
      const std::uint32_t at = out.begin[pairs.second[k] / kParticleBlock]++;
      out.by_second_first[at] = pairs.first[k];
      out.by_second_work_after[at] = work(k);
    }
    for (std::size_t b = 0; b < blocks; ++b)
      for (std::uint32_t a = out.by_second_offset[b + 1]; a-- > out.by_second_offset[b] + 1;)
        out.by_second_work_after[a - 1] += out.by_second_work_after[a];
    out.work_before.resize(pairs.size() + 1);
    out.work_before[0] = 0.0f;
    for (std::uint32_t k = 0; k < pairs.size(); ++k) out.work_before[k + 1] = out.work_before[k] + work(k);
    // Work limits in halves of a pair's work: the bisection ends on the smallest that needs no more
    // ranges than threads.
    std::size_t lo = 0, hi = 2 * pairs.size();
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (greedy_cut(out, pairs, n, blocks, 0.5 * static_cast<double>(mid), nullptr) <= wanted) hi = mid;
      else lo = mid + 1;
    }
    out.begin.clear();
    greedy_cut(out, pairs, n, blocks, 0.5 * static_cast<double>(lo), &out.begin);
    for (std::uint32_t& b : out.begin) b *= kParticleBlock;
  }
  const std::size_t r_count = out.begin.size();
  out.begin.push_back(static_cast<std::uint32_t>(n));

  // Crossing pairs, range by range (so ascending), and how many each range receives.
  out.crossing.clear();
  out.crossing_offset.assign(r_count + 1, 0);
  out.incoming_offset.assign(r_count + 1, 0);
  for (std::size_t r = 0; r < r_count; ++r) {
    const std::uint32_t end = out.begin[r + 1];
    const std::uint32_t k0 = pairs.first_offset[out.begin[r]], k1 = pairs.first_offset[end];
    for (std::uint32_t k = k0; k < k1; ++k) {
      const std::uint32_t j = pairs.second[k];
      if (j < end) continue;
      out.crossing.push_back(k);
      const std::size_t to = std::upper_bound(out.begin.begin(), out.begin.end(), j) - out.begin.begin() - 1;
      ++out.incoming_offset[to + 1];
    }
    out.crossing_offset[r + 1] = static_cast<std::uint32_t>(out.crossing.size());
  }
  for (std::size_t r = 0; r < r_count; ++r) out.incoming_offset[r + 1] += out.incoming_offset[r];
  // One pass per receiving range keeps each range's entries ascending (and needs no
  // scratch: the rebuild allocates only when the lists outgrow their capacity).
  out.incoming.resize(out.crossing.size());
  for (std::size_t to = 0; to < r_count; ++to) {
    std::uint32_t e = out.incoming_offset[to];
    for (std::uint32_t q = out.crossing_offset[0]; q < out.crossing_offset[to]; ++q) {
      const std::uint32_t j = pairs.second[out.crossing[q]];
      if (j >= out.begin[to] && j < out.begin[to + 1]) out.incoming[e++] = q;
    }
  }
  out.load.resize(out.crossing.size());
  out.deferred.resize(r_count * kPairChunk);
  out.deferred_count.assign(r_count, 0);
}

}  // namespace shearlab::engine

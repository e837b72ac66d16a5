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
         bytes(load) + bytes(deferred) + bytes(deferred_count);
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
}

void build_thread_ranges(std::size_t n, const PairList& pairs, int threads, ThreadRanges& out) {
  const std::size_t blocks = (n + kParticleBlock - 1) / kParticleBlock;
  const std::size_t r_count = std::max<std::size_t>(1, std::min<std::size_t>(threads > 1 ? threads : 1, blocks));
  out.begin.resize(r_count + 1);
  for (std::size_t r = 0; r < r_count; ++r)
    out.begin[r] = static_cast<std::uint32_t>(std::min(n, kParticleBlock * ((r * blocks) / r_count)));
  out.begin[r_count] = static_cast<std::uint32_t>(n);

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

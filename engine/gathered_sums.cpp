#include "engine/gathered_sums.h"

#include <algorithm>

namespace shearlab::engine {

namespace {

template <class T, class A>
void release(std::vector<T, A>& v) {
  v.clear();
  v.shrink_to_fit();
}

// Measured on the shared workload (2 threads): with every pair at 1 the run holding more
// touching pairs took up to 40 % longer; at 0.2 the two are within a few per cent.
constexpr double kApartWork = 0.2;

// Cut points that split the measured time evenly: the time is taken as spread evenly over
// each part's items, and the cuts are rounded to multiples of `grain` (the end stays).
// `out` is scratch of the cut's size (the step allocates nothing).
void even_out(std::vector<std::uint32_t>& cut, const std::vector<double>& seconds, std::size_t grain,
              std::vector<std::uint32_t>& out) {
  const std::size_t parts = seconds.size();
  double total = 0.0;
  for (double s : seconds) total += s;
  if (!(total > 0.0)) return;
  out.front() = cut.front();
  out.back() = cut.back();
  double before = 0.0;  // time of the parts wholly before part h
  std::size_t h = 0;
  for (std::size_t g = 1; g < parts; ++g) {
    const double target = total * static_cast<double>(g) / static_cast<double>(parts);
    while (h + 1 < parts && before + seconds[h] < target) before += seconds[h++];
    const double within = seconds[h] > 0.0 ? std::clamp((target - before) / seconds[h], 0.0, 1.0) : 0.0;
    const double x = cut[h] + within * (static_cast<double>(cut[h + 1]) - cut[h]);
    const std::size_t rounded = static_cast<std::size_t>(x / static_cast<double>(grain) + 0.5) * grain;
    out[g] = static_cast<std::uint32_t>(std::clamp<std::size_t>(rounded, out[g - 1], cut.back()));
  }
  cut.swap(out);
}

// Which shared particles a later part continues in its loop (GatheredSums::continued), and
// what its thread waits for: a particle with pairs in two parts only, whose last pair in
// its owner lies in the first part of the owner's run and whose first pair in the other in
// the last part of that one's, at least half a run apart, so that the wait is almost
// never a wait. O(pairs of the shared particles).
constexpr double kContinuedLead = 0.5;

void assign_continued(std::size_t n, const PairList& pairs, GatheredSums& s) {
  const std::size_t parts = s.parts();
  const std::uint32_t* off = pairs.first_offset.data();
  const std::vector<std::uint32_t>& cut = s.pair_cut;
  const auto part_of = [&](std::uint32_t k) {
    return static_cast<std::size_t>(std::upper_bound(cut.begin(), cut.end(), k) - cut.begin()) - 1;
  };
  const auto at = [&](std::size_t g, std::uint32_t k) {  // where in part g's run pair k lies, 0 to 1
    return static_cast<double>(k - cut[g]) / static_cast<double>(std::max<std::uint32_t>(1, cut[g + 1] - cut[g]));
  };
  s.continued.assign(n, kNotContinued);
  s.wait_part.assign((pairs.size() + kPairChunk - 1) / kPairChunk, kNotContinued);
  s.wait_pairs.assign(s.wait_part.size(), 0);
  s.steal_floor.assign(parts, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!s.shared[i]) continue;
    // Its pairs in ascending order: as second body, then as first (first < second).
    const std::size_t o = s.owner[i];
    std::uint32_t last_in_owner = 0, first_in_later = 0;
    std::size_t later = parts;
    bool two = true;
    const auto visit = [&](std::uint32_t k) {
      const std::size_t g = part_of(k);
      if (g == o) {
        last_in_owner = k;
      } else if (later == parts) {
        later = g;
        first_in_later = k;
      } else if (g != later) {
        two = false;
      }
    };
    for (std::uint32_t e = s.by_second_offset[i]; e < s.by_second_offset[i + 1]; ++e) visit(s.by_second[e]);
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) visit(k);
    if (!two || later == parts || at(later, first_in_later) - at(o, last_in_owner) < kContinuedLead) continue;
    const std::uint32_t c = first_in_later / kPairChunk;
    if (s.wait_part[c] != kNotContinued && s.wait_part[c] != o) continue;
    s.continued[i] = static_cast<std::uint8_t>(later);
    s.wait_part[c] = static_cast<std::uint8_t>(o);
    s.wait_pairs[c] = std::max(s.wait_pairs[c], last_in_owner + 1);
    s.steal_floor[o] = std::max(s.steal_floor[o], last_in_owner + 1);
  }
}

// Each part's range of particles, the owners and the shared particles, and what each part
// zeroes, from the cuts. O(pairs), at a build and at a rebalance.
void assign_owners(std::size_t n, const PairList& pairs, GatheredSums& s) {
  const std::size_t parts = s.parts();
  const std::size_t m = pairs.size();
  s.zero_cut.resize(parts + 1);
  s.zero_cut.front() = 0;
  s.zero_cut.back() = static_cast<std::uint32_t>(n);
  for (std::size_t g = 1; g < parts; ++g)
    s.zero_cut[g] = s.pair_cut[g] < m ? pairs.first[s.pair_cut[g]] : static_cast<std::uint32_t>(n);
  s.owner.resize(n);
  for (std::size_t g = 0; g < parts; ++g)
    std::fill(s.owner.begin() + s.zero_cut[g], s.owner.begin() + s.zero_cut[g + 1], static_cast<std::uint8_t>(g));
  // The parts in ascending order: a particle's first pair met is its lowest. `shared`
  // counts parts met, 0, 1 or 2 (two or more), then says whether it met two.
  s.shared.assign(n, 0);
  for (std::size_t g = 0; g < parts; ++g) {
    const auto part = static_cast<std::uint8_t>(g);
    for (std::size_t k = s.pair_cut[g]; k < s.pair_cut[g + 1]; ++k) {
      for (const std::uint32_t b : {pairs.first[k], pairs.second[k]}) {
        if (s.shared[b] == 0) {
          s.owner[b] = part;
          s.shared[b] = 1;
        } else if (s.owner[b] != part) {
          s.shared[b] = 2;
        }
      }
    }
  }
  for (auto& x : s.shared) x = x == 2 ? 1 : 0;
  // What each part zeroes outside its range, by part, ascending (a counting sort; the
  // scratch holds n, so nothing is allocated here).
  s.zero_extra_offset.assign(parts + 1, 0);
  for (std::size_t h = 1; h < parts; ++h)
    for (std::uint32_t i = s.zero_cut[h]; i < s.zero_cut[h + 1]; ++i)
      if (s.owner[i] != h) ++s.zero_extra_offset[s.owner[i] + 1];
  for (std::size_t g = 0; g < parts; ++g) s.zero_extra_offset[g + 1] += s.zero_extra_offset[g];
  for (std::size_t h = 1; h < parts; ++h)
    for (std::uint32_t i = s.zero_cut[h]; i < s.zero_cut[h + 1]; ++i)
      if (s.owner[i] != h) s.zero_extra[s.zero_extra_offset[s.owner[i]]++] = i;
  for (std::size_t g = parts; g > 0; --g) s.zero_extra_offset[g] = s.zero_extra_offset[g - 1];
  s.zero_extra_offset[0] = 0;
  assign_continued(n, pairs, s);
  // The part whose loop completes a particle: its owner, the part continuing it, or none.
  const auto completes = [&](std::size_t i) {
    return s.shared[i] == 0 ? s.owner[i] : s.continued[i] != kNotContinued ? s.continued[i] : kShared;
  };
  s.block_owner.resize((n + kParticleBlock - 1) / kParticleBlock);
  for (std::size_t c = 0; c < s.block_owner.size(); ++c) {
    const std::size_t i0 = c * kParticleBlock, i1 = std::min(n, i0 + kParticleBlock);
    const std::uint8_t o = completes(i0);
    bool whole = true;
    for (std::size_t i = i0; i < i1; ++i) whole = whole && completes(i) == o;
    s.block_owner[c] = whole ? o : kShared;
  }
  s.chunk_owned.assign((m + kPairChunk - 1) / kPairChunk, 0);
  for (std::size_t g = 0; g < parts; ++g)
    for (std::size_t k0 = s.pair_cut[g]; k0 < s.pair_cut[g + 1]; k0 += kPairChunk) {
      bool all = true;
      for (std::size_t k = k0; k < std::min<std::size_t>(k0 + kPairChunk, s.pair_cut[g + 1]); ++k)
        for (const std::uint32_t b : {pairs.first[k], pairs.second[k]})
          all = all && (s.owner[b] == g || s.continued[b] == g);
      s.chunk_owned[k0 / kPairChunk] = all ? 1 : 0;
    }
  s.claimed.resize(s.block_owner.size());
  if (s.pairs_done.size() != parts) s.pairs_done = std::vector<GatheredSums::PartDone>(parts);
  if (s.open_chunks.size() != parts) s.open_chunks = std::vector<GatheredSums::OpenChunks>(parts);
  if (s.progress.size() != parts) s.progress = std::vector<GatheredSums::Progress>(parts);
  s.restart_epochs();
}

}  // namespace

void GatheredSums::restart_epochs() {
  std::fill(claimed.begin(), claimed.end(), 0u);
  for (PartDone& d : pairs_done) d.epoch.store(0, std::memory_order_relaxed);
  epoch = 0;
}

void GatheredSums::rebalance(const PairList& pairs) {
  // A part's time covers the chunks its own thread computed: scaled to all of its chunks.
  for (std::size_t g = 0; g < parts(); ++g) {
    const std::uint64_t all = steps_timed * ((pair_cut[g + 1] - pair_cut[g] + kPairChunk - 1) / kPairChunk);
    if (own_chunks[g] > 0 && own_chunks[g] < all)
      pair_seconds[g] *= static_cast<double>(all) / static_cast<double>(own_chunks[g]);
  }
  std::fill(own_chunks.begin(), own_chunks.end(), 0);
  scratch_cut = pair_cut;
  even_out(pair_cut, pair_seconds, kPairChunk, scratch_cut);
  // even_out leaves the cut it replaced (or the same one) in scratch_cut.
  const bool pairs_moved = pair_cut != scratch_cut;
  even_out(particle_cut, particle_seconds, kParticleBlock, scratch_cut);
  // The owners, the shared and continued particles and the blocks owned whole follow from
  // the pair cut alone (the particle cut only orders the claims after the barrier). Most
  // rebalances leave the pair cut where it was (about 3 in 4 on the shared workload), and
  // redoing them is O(pairs) on one thread while the others wait.
  if (pairs_moved) assign_owners(owner.size(), pairs, *this);
  std::fill(pair_seconds.begin(), pair_seconds.end(), 0.0);
  std::fill(particle_seconds.begin(), particle_seconds.end(), 0.0);
  steps_timed = 0;
}

std::size_t GatheredSums::memory_bytes() const {
  return capacity_bytes(pair_cut) + capacity_bytes(particle_cut) + capacity_bytes(zero_cut) +
         capacity_bytes(zero_extra) + capacity_bytes(zero_extra_offset) + capacity_bytes(owner) +
         capacity_bytes(shared) + capacity_bytes(continued) + capacity_bytes(wait_part) +
         capacity_bytes(wait_pairs) + capacity_bytes(steal_floor) + capacity_bytes(progress) +
         capacity_bytes(block_owner) + capacity_bytes(chunk_owned) + capacity_bytes(claimed) +
         capacity_bytes(pairs_done) + capacity_bytes(open_chunks) +
         capacity_bytes(own_chunks) + capacity_bytes(phase_clock) +
         capacity_bytes(by_second_offset) + capacity_bytes(by_second) + capacity_bytes(torques) +
         capacity_bytes(pair_seconds) + capacity_bytes(particle_seconds) +
         capacity_bytes(scratch_cut);
}

void GatheredSums::clear() {
  release(pair_cut);
  release(particle_cut);
  release(zero_cut);
  release(zero_extra);
  release(zero_extra_offset);
  release(owner);
  release(shared);
  release(continued);
  release(wait_part);
  release(wait_pairs);
  release(steal_floor);
  std::vector<Progress>().swap(progress);
  release(block_owner);
  release(chunk_owned);
  release(claimed);
  std::vector<PartDone>().swap(pairs_done);
  std::vector<OpenChunks>().swap(open_chunks);
  release(own_chunks);
  release(phase_clock);
  release(by_second_offset);
  release(by_second);
  release(torques);
  release(pair_seconds);
  release(scratch_cut);
  release(particle_seconds);
  steps_timed = 0;
}

void build_gathered_sums(std::size_t n, const PairList& pairs, int threads, GatheredSums& out) {
  const std::size_t m = pairs.size();
  const std::size_t nchunks = (m + kPairChunk - 1) / kPairChunk;
  const std::size_t blocks = (n + kParticleBlock - 1) / kParticleBlock;
  // At most 254 parts: owner holds a part in a byte, kNotContinued and kShared aside.
  const std::size_t parts = std::min<std::size_t>({threads > 1 ? static_cast<std::size_t>(threads) : 1, nchunks,
                                                   blocks, kNotContinued});
  if (parts < 2) {
    out.clear();
    return;
  }
  // Pairs: each part takes chunks until its share of the work (rounded to whole chunks).
  double total = 0.0;
  for (std::size_t k = 0; k < m; ++k) total += (pairs.state[k] & kTouching) ? 1.0 : kApartWork;
  out.pair_cut.assign(1, 0);
  double work = 0.0;
  std::size_t k = 0;
  for (std::size_t c = 0; c < nchunks && out.pair_cut.size() < parts; ++c) {
    const std::size_t k1 = std::min(m, (c + 1) * kPairChunk);
    for (; k < k1; ++k) work += (pairs.state[k] & kTouching) ? 1.0 : kApartWork;
    const double share = total * static_cast<double>(out.pair_cut.size()) / static_cast<double>(parts);
    if (work >= share) out.pair_cut.push_back(static_cast<std::uint32_t>(k1));
  }
  while (out.pair_cut.size() < parts) out.pair_cut.push_back(static_cast<std::uint32_t>(m));
  out.pair_cut.push_back(static_cast<std::uint32_t>(m));
  // Particles: whole blocks, as evenly as they go.
  out.particle_cut.resize(parts + 1);
  for (std::size_t g = 0; g <= parts; ++g)
    out.particle_cut[g] = static_cast<std::uint32_t>(std::min(n, (blocks * g / parts) * kParticleBlock));
  // Pairs by second body, ascending within each (a counting sort in pair order).
  out.by_second_offset.assign(n + 1, 0);
  for (std::size_t q = 0; q < m; ++q) ++out.by_second_offset[pairs.second[q] + 1];
  for (std::size_t i = 0; i < n; ++i) out.by_second_offset[i + 1] += out.by_second_offset[i];
  if (m > out.by_second.capacity()) out.by_second.reserve(m + m / 16 + 16);  // as the pair list
  out.by_second.resize(m);
  // The offsets double as fill cursors, then are shifted back by one particle.
  for (std::size_t q = 0; q < m; ++q) out.by_second[out.by_second_offset[pairs.second[q]]++] = static_cast<std::uint32_t>(q);
  for (std::size_t i = n; i > 0; --i) out.by_second_offset[i] = out.by_second_offset[i - 1];
  out.by_second_offset[0] = 0;
  if (2 * m > out.torques.capacity()) out.torques.reserve(2 * (m + m / 16 + 16));
  out.torques.assign(2 * m, Vec3::Zero());
  if (n > out.zero_extra.capacity()) out.zero_extra.reserve(n);
  out.zero_extra.resize(n);  // scratch: its first zero_extra_offset[parts] entries hold the list
  assign_owners(n, pairs, out);
  if (out.phase_clock.size() != parts) out.phase_clock.assign(parts, {});
  out.scratch_cut.assign(parts + 1, 0);
  out.pair_seconds.assign(parts, 0.0);
  out.particle_seconds.assign(parts, 0.0);
  out.own_chunks.assign(parts, 0);
  out.steps_timed = 0;
}

}  // namespace shearlab::engine

#include "engine/neighbors.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"

namespace shearlab::engine {

namespace {

constexpr std::size_t kMaxCellsPerParticle = 8;
// Fewer particles build on one thread: the fork and join would cost about as much as the
// build's share of the other thread.
constexpr std::size_t kThreadedBuildFrom = 512;

int axis_cell(double coord, double lo, double inv_size) {
  return static_cast<int>(std::floor((coord - lo) * inv_size));
}

}  // namespace

double NeighborList::build(Particles& p, PeriodicCell& cell, const std::vector<Wall>& walls, double skin) {
  const std::size_t n = p.size();
  cell.reduce_offset();
  double remap_work = 0.0;
  if (cell.any_periodic()) {
    for (std::size_t i = 0; i < n; ++i) {
      const double vx = p.velocity[i].x();
      cell.wrap(p.position[i], p.velocity[i]);
      const double vx1 = p.velocity[i].x();
      if (vx1 != vx && !p.attached(i)) remap_work += 0.5 * p.mass[i] * (vx1 * vx1 - vx * vx);
    }
  }

  // Threaded runs carry the history in the buffer of the pairs' torques, free between steps.
  const bool borrow = sums_.parts() >= 2;
  if (borrow) old_history_.swap(sums_.torques);
  keep_history(n);
  build_pairs(p, cell, skin);
  if (borrow) old_history_.swap(sums_.torques);
  build_sums();
  build_wall_candidates(p, walls, skin);

  reference_.assign(p.position.begin(), p.position.end());
  reference_offset_ = cell.shear_offset;
  wall_reference_point_.resize(walls.size());
  wall_reference_normal_.resize(walls.size());
  wall_reach_.resize(walls.size());
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  double rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    lo = lo.cwiseMin(p.position[i]);
    hi = hi.cwiseMax(p.position[i]);
    rmax = std::max(rmax, p.radius[i]);
  }
  const double diagonal = n > 0 ? (hi - lo).norm() : 0.0;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    wall_reference_point_[w] = walls[w].point;
    wall_reference_normal_[w] = walls[w].normal;
    const double extent = std::min(std::hypot(walls[w].half_u, walls[w].half_v),
                                   diagonal + (walls[w].point - lo).norm());
    wall_reach_[w] = extent + 2.0 * rmax + skin;
  }
  affine_slack_ = 0.0;
  max_cutoff_ = 2.0 * rmax + skin;
  pairs_.reach = max_cutoff_;
  pairs_.reset_screening();
  ++builds_;
  built_ = true;
  return remap_work;
}

void NeighborList::stretch(int axis, double lo, double factor, double max_cutoff) {
  for (Vec3& x : reference_) x[axis] = lo + (x[axis] - lo) * factor;
  if (axis == 0) reference_offset_ *= factor;
  affine_slack_ += std::abs(1.0 - factor) * max_cutoff;
  // d_axis scales by the factor: a pair within reach closes by at most |1 - factor| reach
  // (over 1 - |1 - factor|, as in close_in, for the pair that was just outside it).
  const double s = std::abs(1.0 - factor);
  pairs_.approach += s < 0.5 ? s * pairs_.reach / (1.0 - s) : std::numeric_limits<double>::infinity();
}

void NeighborList::close_in(double max_step_nonaffine, double step_shear) {
  // In one step d = x_j + shift - x_i changes by e_j - e_i + d gamma d_z e_x (the image
  // shift moves by d gamma Lz per image in z), so |d| closes by at most 2 max|e| +
  // |d gamma| |d_z|. A pair that ends the step within reach began it within reach plus
  // that change, hence the 1 / (1 - |d gamma|). An infinite or NaN step screens every
  // pair until the next build.
  const double g = std::abs(step_shear);
  const double closing = g < 0.5 ? (2.0 * max_step_nonaffine + g * pairs_.reach) / (1.0 - g)
                                  : std::numeric_limits<double>::infinity();
  pairs_.approach = closing >= 0.0 ? pairs_.approach + closing : std::numeric_limits<double>::infinity();
}

void NeighborList::keep_history(std::size_t n) {
  // Only contacts with a non-zero history need carrying: copy those (about half the
  // Verlet pairs) aside, indexed by their first particle, instead of double-buffering
  // the whole list.
  auto carried = [](const contact::History& h) {
    return h.shear_force.squaredNorm() > 0.0 || h.rolling_moment.squaredNorm() > 0.0;
  };
  const PairList& pl = pairs_;
  std::size_t carry = 0;
  for (std::size_t k = 0; k < pl.size(); ++k) carry += carried(pl.history[k]) ? 1 : 0;
  if (carry > old_second_.capacity()) old_second_.reserve(carry + carry / 16 + 16);
  if (2 * carry > old_history_.capacity()) old_history_.reserve(2 * (carry + carry / 16 + 16));
  old_second_.clear();
  old_history_.clear();
  old_first_offset_.assign(n + 1, 0);
  for (std::size_t k = 0; k < pl.size(); ++k) {
    if (pl.first[k] >= n || !carried(pl.history[k])) continue;
    old_second_.push_back(pl.second[k]);
    old_history_.push_back(pl.history[k].shear_force);
    old_history_.push_back(pl.history[k].rolling_moment);
    ++old_first_offset_[pl.first[k] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) old_first_offset_[i + 1] += old_first_offset_[i];
  old_wall_.clear();
  old_wall_history_.clear();
  old_particle_offset_.assign(n + 1, 0);
  const WallContactList& wl = walls_;
  for (std::size_t k = 0; k < wl.size(); ++k) {
    if (wl.particle[k] >= n || !carried(wl.history[k])) continue;
    old_wall_.push_back(wl.wall[k]);
    old_wall_history_.push_back(wl.history[k]);
    ++old_particle_offset_[wl.particle[k] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) old_particle_offset_[i + 1] += old_particle_offset_[i];
}

double NeighborList::shear_since_build(const PeriodicCell& cell, double shear_offset) const {
  return cell.sheared() ? (shear_offset - reference_offset_) / cell.length().z() : 0.0;
}

bool NeighborList::stale(double max_nonaffine, double max_displacement, const PeriodicCell& cell,
                         const std::vector<Wall>& walls, double skin) const {
  if (!built_) return true;
  // A pair's separation d = d_ref + d_gamma d_ref,z e_x + (w_j - w_i), so |d| >= (1 -
  // |d_gamma|) |d_ref| - 2 max|w|; with |d_ref| >= R_i + R_j + skin for every pair
  // outside the list, none can touch while the sum below stays within the skin.
  const double dgamma = std::abs(shear_since_build(cell, cell.shear_offset));
  if (2.0 * max_nonaffine + dgamma * max_cutoff_ + affine_slack_ > skin) return true;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const double turn = (walls[w].normal - wall_reference_normal_[w]).norm();
    const double travel = (walls[w].point - wall_reference_point_[w]).norm() + turn * wall_reach_[w];
    if (max_displacement + travel > skin) return true;
  }
  return false;
}

void NeighborList::build_pairs(const Particles& p, const PeriodicCell& cell, double skin) {
  const std::size_t n = p.size();
  PairList& out = pairs_;
  out.first_offset.assign(n + 1, 0);

  double rmax = 0.0;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    rmax = std::max(rmax, p.radius[i]);
    lo = lo.cwiseMin(p.position[i]);
    hi = hi.cwiseMax(p.position[i]);
  }
  const double cutoff = 2.0 * rmax + skin;
  const Vec3 box = cell.length();
  std::array<int, 3> nc{};
  Vec3 grid_lo, size;
  for (int a = 0; a < 3; ++a) {
    if (cell.periodic[a]) {
      if (box[a] < 2.0 * cutoff)
        throw InputError("", "box", std::string("too small along ") + "xyz"[a] + ": its length " +
                                        std::to_string(box[a]) + " m must be at least 2 (2 R_max + skin) = " +
                                        std::to_string(2.0 * cutoff) + " m");
      grid_lo[a] = cell.lo[a];
      nc[a] = std::max(1, static_cast<int>(std::floor(box[a] / cutoff)));
      size[a] = box[a] / nc[a];
    } else {
      grid_lo[a] = n > 0 ? lo[a] : 0.0;
      const double extent = n > 0 ? hi[a] - lo[a] : 0.0;
      nc[a] = std::max(1, static_cast<int>(std::floor(extent / cutoff)));
      size[a] = std::max(extent / nc[a], cutoff);
    }
  }
  // Scattered particles in an open box: coarsen so that the grid stays O(n).
  while (static_cast<double>(nc[0]) * nc[1] * nc[2] > static_cast<double>(kMaxCellsPerParticle * n + 64)) {
    const int a = static_cast<int>(std::max_element(nc.begin(), nc.end()) - nc.begin());
    nc[a] = std::max(1, nc[a] / 2);
    size[a] = cell.periodic[a] ? box[a] / nc[a] : size[a] * 2.0;
  }
  const Vec3 inv_size = size.cwiseInverse();
  const std::size_t ncells = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
  cell_head_.assign(ncells, -1);
  cell_next_.resize(n);
  auto clamp_cell = [&](int c, int a) { return std::min(std::max(c, 0), nc[a] - 1); };
  // Insert in descending order so that each cell lists its particles in ascending order.
  for (std::size_t k = n; k-- > 0;) {
    std::array<int, 3> c{};
    for (int a = 0; a < 3; ++a) c[a] = clamp_cell(axis_cell(p.position[k][a], grid_lo[a], inv_size[a]), a);
    const std::size_t id = (static_cast<std::size_t>(c[2]) * nc[1] + c[1]) * nc[0] + c[0];
    cell_next_[k] = cell_head_[id];
    cell_head_[id] = static_cast<std::int32_t>(k);
  }

  // Range of cells (with their image index) covering [x - reach, x + reach] along axis a.
  auto cell_range = [&](double x, double reach, int a, int& from, int& to) {
    from = axis_cell(x - reach, grid_lo[a], inv_size[a]);
    to = axis_cell(x + reach, grid_lo[a], inv_size[a]);
    if (!cell.periodic[a]) {
      from = clamp_cell(from, a);
      to = clamp_cell(to, a);
    }
  };
  auto split = [&](int c, int a, int& wrapped) {
    const int m = nc[a];
    const int q = (c >= 0) ? c / m : -((-c + m - 1) / m);
    wrapped = c - q * m;
    return q;  // image index
  };

  // Every j > i within cut-off of i, in a fixed order (cells z, y, x with their images, then
  // each cell's list): visit(j, image).
  const auto for_each_neighbor = [&](std::size_t i, auto&& visit) {
    const Vec3 xi = p.position[i];
    const double reach = p.radius[i] + rmax + skin;
    int z0, z1;
    cell_range(xi.z(), reach, 2, z0, z1);
    for (int cz = z0; cz <= z1; ++cz) {
      int wz = 0;
      const int iz = cell.periodic[2] ? split(cz, 2, wz) : (wz = cz, 0);
      // Across a sheared boundary the image row is displaced by iz * offset in x.
      const double xshift = cell.sheared() ? iz * cell.shear_offset : 0.0;
      int y0, y1;
      cell_range(xi.y(), reach, 1, y0, y1);
      for (int cy = y0; cy <= y1; ++cy) {
        int wy = 0;
        const int iy = cell.periodic[1] ? split(cy, 1, wy) : (wy = cy, 0);
        int x0, x1;
        cell_range(xi.x() - xshift, reach, 0, x0, x1);
        for (int cx = x0; cx <= x1; ++cx) {
          int wx = 0;
          const int ix = cell.periodic[0] ? split(cx, 0, wx) : (wx = cx, 0);
          const Image im{static_cast<std::int8_t>(ix), static_cast<std::int8_t>(iy), static_cast<std::int8_t>(iz)};
          const Vec3 shift = cell.image_shift(im);
          const std::size_t id = (static_cast<std::size_t>(wz) * nc[1] + wy) * nc[0] + wx;
          for (std::int32_t j = cell_head_[id]; j >= 0; j = cell_next_[j]) {
            if (static_cast<std::size_t>(j) <= i) continue;
            const double cut = p.radius[i] + p.radius[j] + skin;
            if ((p.position[j] + shift - xi).squaredNorm() >= cut * cut) continue;
            visit(static_cast<std::uint32_t>(j), im);
          }
        }
      }
    }
  };

  // Two passes over contiguous runs of particles, one per thread: count each particle's
  // pairs, then fill them in at their offsets. Each particle's pairs and their order are
  // those of one thread, so the list is the same whatever the thread count; the build is
  // serial work between steps otherwise (with 4 builds in 10,000 steps of the shared
  // workload, about 1 % of a two-thread run).
  const long long count_n = static_cast<long long>(n);
  const int build_threads = n >= kThreadedBuildFrom ? std::max(1, threads_) : 1;
#pragma omp parallel for num_threads(build_threads) schedule(static) if (build_threads > 1)
  for (long long ii = 0; ii < count_n; ++ii) {
    std::uint32_t c = 0;
    for_each_neighbor(static_cast<std::size_t>(ii), [&](std::uint32_t, const Image&) { ++c; });
    out.first_offset[ii + 1] = c;
  }
  for (std::size_t i = 0; i < n; ++i) out.first_offset[i + 1] += out.first_offset[i];
  const std::size_t count = out.first_offset[n];
  // Reserved with a little room: vectors grown by doubling would hold up to twice the
  // memory. A rebuild is rare; memory per particle counts.
  if (count > out.first.capacity()) out.reserve(count + count / 16 + 16);
  // Every entry is written below, on the build's threads (resizing without clearing
  // zeroes only the new ones; the screening marks are reset after the build).
  out.resize(count);
#pragma omp parallel for num_threads(build_threads) schedule(static) if (build_threads > 1)
  for (long long ii = 0; ii < count_n; ++ii) {
    const std::size_t i = static_cast<std::size_t>(ii);
    std::uint32_t k = out.first_offset[i];
    const bool had = i + 1 < old_first_offset_.size();
    for_each_neighbor(i, [&](std::uint32_t j, const Image& im) {
      out.first[k] = static_cast<std::uint32_t>(i);
      out.second[k] = j;
      out.image[k] = im;
      // Carry the history of the same pair from the old list (same i, same j: with the
      // minimum-image box at most one image of j can touch i).
      contact::History h;
      if (had) {
        for (std::uint32_t q = old_first_offset_[i]; q < old_first_offset_[i + 1]; ++q) {
          if (old_second_[q] == j) {
            h.shear_force = old_history_[2 * q];
            h.rolling_moment = old_history_[2 * q + 1];
            break;
          }
        }
      }
      out.history[k] = h;
      // A pair that carries history was touching: flag it so that the force loop clears
      // that history if the pair has come apart (it skips pairs already flagged apart).
      out.state[k] = (h.shear_force.squaredNorm() > 0.0 || h.rolling_moment.squaredNorm() > 0.0) ? kTouching : 0;
      out.force[k] = Vec3::Zero();
      ++k;
    });
  }
}

void NeighborList::set_threads(int threads) {
  if (threads == threads_) return;
  threads_ = threads;
  if (built_) build_sums();
}

void NeighborList::build_sums() {
  if (threads_ > 1)
    build_gathered_sums(pairs_.first_offset.empty() ? 0 : pairs_.first_offset.size() - 1, pairs_, threads_, sums_);
  else
    sums_.clear();
  // Once the threaded sums are in use, the next builds carry the history in their buffer.
  if (sums_.parts() >= 2) HugePageVector<Vec3>().swap(old_history_);
}

void NeighborList::build_wall_candidates(const Particles& p, const std::vector<Wall>& walls, double skin) {
  const std::size_t n = p.size();
  WallContactList& out = walls_;
  out.particle.clear();
  out.wall.clear();
  out.history.clear();
  out.particle_offset.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const Wall& wall = walls[w];
      const Vec3 rel = p.position[i] - wall.point;
      const double h = rel.dot(wall.normal);
      const double reach = p.radius[i] + skin;
      // One-sided: a centre behind the plane does not touch. But one up to a skin behind it
      // (beside a finite wall's edge) may come in front before the next build, where the
      // law meets it: it is a candidate too.
      if (h >= reach || h <= -skin) continue;
      if (std::abs(rel.dot(wall.axis_u)) > wall.half_u + reach) continue;
      if (std::abs(rel.dot(wall.axis_v())) > wall.half_v + reach) continue;
      out.particle.push_back(static_cast<std::uint32_t>(i));
      out.wall.push_back(static_cast<std::uint32_t>(w));
      contact::History hist;
      if (i + 1 < old_particle_offset_.size()) {
        for (std::uint32_t k = old_particle_offset_[i]; k < old_particle_offset_[i + 1]; ++k) {
          if (old_wall_[k] == w) {
            hist = old_wall_history_[k];
            break;
          }
        }
      }
      out.history.push_back(hist);
    }
    out.particle_offset[i + 1] = static_cast<std::uint32_t>(out.particle.size());
  }
  const std::size_t m = out.particle.size();
  out.state.assign(m, 0);
  out.force.assign(m, Vec3::Zero());
  out.torque.assign(m, Vec3::Zero());
  out.point.assign(m, Vec3::Zero());
}

NeighborList::State NeighborList::state() const {
  return {reference_, reference_offset_, wall_reference_point_, wall_reference_normal_, wall_reach_, affine_slack_,
          max_cutoff_, builds_};
}

void NeighborList::restore(const State& s, PairList pairs, WallContactList walls, bool built) {
  reference_ = s.reference;
  reference_offset_ = s.reference_offset;
  wall_reference_point_ = s.wall_reference_point;
  wall_reference_normal_ = s.wall_reference_normal;
  wall_reach_ = s.wall_reach;
  affine_slack_ = s.affine_slack;
  max_cutoff_ = s.max_cutoff;
  builds_ = s.builds;
  pairs_ = std::move(pairs);
  pairs_.reach = max_cutoff_;
  pairs_.reset_screening();  // exact either way: screening everything once changes nothing
  walls_ = std::move(walls);
  // Not built: the lists only carry their history into the next build, which builds the sums.
  built_ = built;
  if (built) build_sums();
}

}  // namespace shearlab::engine

namespace shearlab::engine {

namespace {
std::size_t list_bytes(const PairList& l) {
  return capacity_bytes(l.first) + capacity_bytes(l.second) + capacity_bytes(l.image) +
         capacity_bytes(l.history) + capacity_bytes(l.state) + capacity_bytes(l.force) +
         capacity_bytes(l.screen_at) + capacity_bytes(l.first_offset);
}
std::size_t list_bytes(const WallContactList& l) {
  return capacity_bytes(l.particle) + capacity_bytes(l.wall) + capacity_bytes(l.history) +
         capacity_bytes(l.state) + capacity_bytes(l.force) + capacity_bytes(l.torque) +
         capacity_bytes(l.point) + capacity_bytes(l.particle_offset);
}
}  // namespace

std::size_t NeighborList::memory_bytes() const {
  return list_bytes(pairs_) + list_bytes(walls_) + capacity_bytes(old_second_) +
         capacity_bytes(old_first_offset_) + capacity_bytes(old_wall_) +
         capacity_bytes(old_particle_offset_) + capacity_bytes(old_history_) +
         capacity_bytes(old_wall_history_) + capacity_bytes(reference_) +
         capacity_bytes(cell_head_) + capacity_bytes(cell_next_) + sums_.memory_bytes();
}

}  // namespace shearlab::engine

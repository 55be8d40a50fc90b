#include "engine/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace ballast::engine {
namespace {

constexpr std::size_t kChunk = 512;                 // particles per work item; fixed so results do not
constexpr std::size_t kMaxCells = std::size_t{1} << 22;  // depend on threads

}  // namespace

void build_pair_list(const SphereArrays& particles, double skin, ThreadPool& pool, PairList& out) {
  const std::size_t n = particles.size();
  out.first.clear();
  out.second.clear();
  out.particle_start.assign(n + 1, 0);
  out.particle_entries.clear();
  if (n == 0) return;

  Vec3 low = Vec3::Constant(std::numeric_limits<double>::max());
  Vec3 high = Vec3::Constant(std::numeric_limits<double>::lowest());
  double max_radius = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!particles.active[i]) continue;
    low = low.cwiseMin(particles.position[i]);
    high = high.cwiseMax(particles.position[i]);
    max_radius = std::max(max_radius, particles.radius[i]);
  }
  if (max_radius == 0.0) return;

  double cell = 2.0 * max_radius + skin;
  std::array<long, 3> dims{};
  for (;;) {
    for (int a = 0; a < 3; ++a) dims[a] = static_cast<long>((high[a] - low[a]) / cell) + 1;
    if (static_cast<std::size_t>(dims[0] * dims[1] * dims[2]) <= kMaxCells) break;
    cell *= 1.5;  // a sparse, widely spread set: fewer, larger cells keep memory bounded
  }
  const std::size_t cell_count = static_cast<std::size_t>(dims[0] * dims[1] * dims[2]);
  auto cell_coords = [&](const Vec3& p) {
    std::array<long, 3> c{};
    for (int a = 0; a < 3; ++a) c[a] = std::clamp(static_cast<long>((p[a] - low[a]) / cell), 0L, dims[a] - 1);
    return c;
  };
  auto cell_index = [&](const std::array<long, 3>& c) {
    return static_cast<std::size_t>((c[2] * dims[1] + c[1]) * dims[0] + c[0]);
  };

  // Counting sort of particles into cells; within a cell, ascending index.
  std::vector<std::uint32_t> cell_start(cell_count + 1, 0), cell_items;
  std::vector<std::uint32_t> particle_cell(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!particles.active[i]) continue;
    particle_cell[i] = static_cast<std::uint32_t>(cell_index(cell_coords(particles.position[i])));
    ++cell_start[particle_cell[i] + 1];
  }
  for (std::size_t c = 0; c < cell_count; ++c) cell_start[c + 1] += cell_start[c];
  cell_items.resize(cell_start[cell_count]);
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      if (particles.active[i]) cell_items[fill[particle_cell[i]]++] = static_cast<std::uint32_t>(i);
    }
  }

  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  std::vector<std::vector<std::uint32_t>> chunk_first(chunks), chunk_second(chunks);
  pool.for_each_chunk(chunks, n, [&](std::size_t chunk) {
    std::vector<std::uint32_t> partners;
    auto& firsts = chunk_first[chunk];
    auto& seconds = chunk_second[chunk];
    const std::size_t end = std::min(n, (chunk + 1) * kChunk);
    for (std::size_t i = chunk * kChunk; i < end; ++i) {
      if (!particles.active[i]) continue;
      partners.clear();
      const Vec3& pi = particles.position[i];
      const auto c = cell_coords(pi);
      for (long dz = -1; dz <= 1; ++dz) {
        for (long dy = -1; dy <= 1; ++dy) {
          for (long dx = -1; dx <= 1; ++dx) {
            const std::array<long, 3> nc{c[0] + dx, c[1] + dy, c[2] + dz};
            if (nc[0] < 0 || nc[1] < 0 || nc[2] < 0 || nc[0] >= dims[0] || nc[1] >= dims[1] || nc[2] >= dims[2])
              continue;
            const std::size_t cell_id = cell_index(nc);
            for (std::uint32_t k = cell_start[cell_id]; k < cell_start[cell_id + 1]; ++k) {
              const std::uint32_t j = cell_items[k];
              if (j <= i || particles.body[j] == particles.body[i]) continue;
              const double reach = particles.radius[i] + particles.radius[j] + skin;
              if ((particles.position[j] - pi).squaredNorm() < reach * reach) partners.push_back(j);
            }
          }
        }
      }
      std::sort(partners.begin(), partners.end());
      for (std::uint32_t j : partners) {
        firsts.push_back(static_cast<std::uint32_t>(i));
        seconds.push_back(j);
      }
    }
  });
  for (std::size_t chunk = 0; chunk < chunks; ++chunk) {
    out.first.insert(out.first.end(), chunk_first[chunk].begin(), chunk_first[chunk].end());
    out.second.insert(out.second.end(), chunk_second[chunk].begin(), chunk_second[chunk].end());
  }

  // Per-particle pair membership, in ascending pair order for a fixed summation order.
  const std::size_t pairs = out.first.size();
  for (std::size_t p = 0; p < pairs; ++p) {
    ++out.particle_start[out.first[p] + 1];
    ++out.particle_start[out.second[p] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) out.particle_start[i + 1] += out.particle_start[i];
  out.particle_entries.resize(out.particle_start[n]);
  std::vector<std::uint32_t> fill(out.particle_start.begin(), out.particle_start.end() - 1);
  for (std::size_t p = 0; p < pairs; ++p) {
    out.particle_entries[fill[out.first[p]]++] = static_cast<std::uint32_t>(2 * p);
    out.particle_entries[fill[out.second[p]]++] = static_cast<std::uint32_t>(2 * p + 1);
  }
}

}  // namespace ballast::engine

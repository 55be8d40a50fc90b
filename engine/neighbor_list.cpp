#include "engine/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace ballast::engine {
namespace {

constexpr std::size_t kChunk = 512;                 // particles per work item; fixed so results do not
constexpr std::size_t kMaxCells = std::size_t{1} << 22;  // depend on threads

}  // namespace

void build_pair_list(const SphereArrays& particles, double skin, ThreadPool& pool, PairList& out,
                     const PeriodicAxis* periodic) {
  const std::size_t n = particles.size();
  out.first.clear();
  out.second.clear();
  out.image.clear();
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
  // Along a periodic axis the cells tile the period exactly (each at least `cell` long) and wrap round.
  const int wrap_axis = periodic ? periodic->axis : -1;
  const double period = periodic ? periodic->length : 0.0;
  if (periodic) {
    low[wrap_axis] = periodic->low;
    high[wrap_axis] = periodic->low + period;
  }

  double cell = 2.0 * max_radius + skin;
  std::array<long, 3> dims{};
  std::array<double, 3> edge{};
  for (;;) {
    for (int a = 0; a < 3; ++a) {
      if (a == wrap_axis) {
        dims[a] = std::max(1L, static_cast<long>(period / cell));
        edge[a] = period / static_cast<double>(dims[a]);
      } else {
        dims[a] = static_cast<long>((high[a] - low[a]) / cell) + 1;
        edge[a] = cell;
      }
    }
    if (static_cast<std::size_t>(dims[0] * dims[1] * dims[2]) <= kMaxCells) break;
    cell *= 1.5;  // a sparse, widely spread set: fewer, larger cells keep memory bounded
  }
  const std::size_t cell_count = static_cast<std::size_t>(dims[0] * dims[1] * dims[2]);
  auto cell_coords = [&](const Vec3& p) {
    std::array<long, 3> c{};
    for (int a = 0; a < 3; ++a) {
      double u = p[a] - low[a];
      if (a == wrap_axis) u -= period * std::floor(u / period);  // a sphere just outside the box, or of a body that straddles it
      c[a] = std::clamp(static_cast<long>(u / edge[a]), 0L, dims[a] - 1);
    }
    return c;
  };
  auto cell_index = [&](const std::array<long, 3>& c) {
    return static_cast<std::size_t>((c[2] * dims[1] + c[1]) * dims[0] + c[0]);
  };
  // The neighbour cells' offsets along each axis; a wrapping axis of fewer than three cells lists each
  // cell once.
  auto neighbour_cells = [&](const std::array<long, 3>& c, int a, std::array<long, 3>& out_cells) {
    int count = 0;
    for (long d = -1; d <= 1; ++d) {
      long k = c[a] + d;
      if (a == wrap_axis) {
        k = (k + dims[a]) % dims[a];
      } else if (k < 0 || k >= dims[a]) {
        continue;
      }
      if (std::find(out_cells.begin(), out_cells.begin() + count, k) == out_cells.begin() + count) out_cells[count++] = k;
    }
    return count;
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
  std::vector<std::vector<std::int8_t>> chunk_image(chunks);
  pool.for_each_chunk(chunks, n, [&](std::size_t chunk) {
    std::vector<std::pair<std::uint32_t, std::int8_t>> partners;
    const std::size_t end = std::min(n, (chunk + 1) * kChunk);
    for (std::size_t i = chunk * kChunk; i < end; ++i) {
      if (!particles.active[i]) continue;
      partners.clear();
      const Vec3& pi = particles.position[i];
      const auto c = cell_coords(pi);
      std::array<std::array<long, 3>, 3> near{};
      std::array<int, 3> near_count{};
      for (int a = 0; a < 3; ++a) near_count[a] = neighbour_cells(c, a, near[a]);
      for (int kz = 0; kz < near_count[2]; ++kz) {
        for (int ky = 0; ky < near_count[1]; ++ky) {
          for (int kx = 0; kx < near_count[0]; ++kx) {
            const std::size_t cell_id = cell_index({near[0][kx], near[1][ky], near[2][kz]});
            for (std::uint32_t k = cell_start[cell_id]; k < cell_start[cell_id + 1]; ++k) {
              const std::uint32_t j = cell_items[k];
              if (j <= i || particles.body[j] == particles.body[i]) continue;
              const double reach = particles.radius[i] + particles.radius[j] + skin;
              Vec3 d = pi - particles.position[j];
              std::int8_t image = 0;
              if (periodic) {
                // The nearest image of j: the period is more than twice any reach, so no other can touch.
                image = static_cast<std::int8_t>(-std::nearbyint(d[wrap_axis] / period));
                d[wrap_axis] += image * period;
              }
              if (d.squaredNorm() < reach * reach) partners.emplace_back(j, image);
            }
          }
        }
      }
      std::sort(partners.begin(), partners.end());
      for (const auto& [j, image] : partners) {
        chunk_first[chunk].push_back(static_cast<std::uint32_t>(i));
        chunk_second[chunk].push_back(j);
        if (periodic) chunk_image[chunk].push_back(image);
      }
    }
  });
  for (std::size_t chunk = 0; chunk < chunks; ++chunk) {
    out.first.insert(out.first.end(), chunk_first[chunk].begin(), chunk_first[chunk].end());
    out.second.insert(out.second.end(), chunk_second[chunk].begin(), chunk_second[chunk].end());
    out.image.insert(out.image.end(), chunk_image[chunk].begin(), chunk_image[chunk].end());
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

// The heap measurement rule, written down once:
//
//  1. Membership. Bodies whose spheres lie over the cylinder's disc (centre within the cylinder's radius
//     of its axis, horizontally) seed the heap. The heap then takes in every body that has a sphere whose
//     surface comes within `gap` of a heap sphere's surface (gap = gap_diameters mean particle sizes),
//     repeatedly, so it grows outward from the disc and stops where a gap wider than that opens. The rest
//     are strays, left out as the laboratory leaves out stones that rolled away from the heap.
//  2. Apex height H: the highest sphere top of the heap above the floor.
//  3. Base radius L_i along direction i (unit vector d_i at 360 i / n degrees from +x, from the axis): the
//     largest reach (projection on d_i plus the sphere's radius) of the heap's spheres whose centres lie
//     ahead of the axis and within the strip half-width of the ray.
//  4. alpha = arctan(n H / sum L_i), seed paper Eq. (2); per direction arctan(H / L_i).
//  5. Slope fit per direction: the strip's spheres binned by their distance along the ray (bins one mean
//     size wide); in each bin the highest sphere top is a point of the free surface. Bins over the
//     cylinder's disc (the flat top) and bins lower than 1.5 mean sizes (the one-layer toe) are left out; a
//     least-squares line through the rest gives the slope, and the angle is arctan(-slope).
//  6. No heap: when under `min_heap_fraction` of the bodies are in the heap, H is under
//     `min_height_diameters` mean sizes, or a direction has no heap sphere in its strip.
#include "engine/heap_measurement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "engine/errors.hpp"

namespace ballast::engine {
namespace {

constexpr double kPi = 3.14159265358979323846;
double degrees(double radians) { return radians * 180.0 / kPi; }

void check_input(const HeapInput& in, const HeapRule& rule) {
  if (rule.directions < 1 || rule.directions > 360) throw SceneError("heap rule: directions must be 1..360");
  for (const auto& [value, name] : {std::pair{rule.gap_diameters, "gap_diameters"},
                                    std::pair{rule.strip_half_width_diameters, "strip_half_width_diameters"}}) {
    if (!(value > 0.0) || !std::isfinite(value)) throw SceneError(std::string("heap rule: ") + name + " must be > 0");
  }
  if (!(rule.min_height_diameters >= 0.0) || !(rule.min_heap_fraction >= 0.0 && rule.min_heap_fraction <= 1.0)) {
    throw SceneError("heap rule: min_height_diameters must be >= 0 and min_heap_fraction in [0, 1]");
  }
  if (in.radii.size() != in.centres.size() || in.body.size() != in.centres.size()) {
    throw SceneError("heap input: centres, radii and body must have one entry per sphere");
  }
  if (in.centres.empty()) throw SceneError("heap input: no spheres to measure");
  for (std::size_t s = 0; s < in.centres.size(); ++s) {
    if (in.body[s] >= in.body_sizes.size()) throw SceneError("heap input: sphere " + std::to_string(s) + " has no body size");
    if (!(in.radii[s] > 0.0) || !in.centres[s].allFinite()) {
      throw SceneError("heap input: sphere " + std::to_string(s) + " needs a finite centre and a radius > 0");
    }
  }
  for (double size : in.body_sizes) {
    if (!(size > 0.0) || !std::isfinite(size)) throw SceneError("heap input: body sizes must be > 0");
  }
  if (!(in.cylinder_radius > 0.0)) throw SceneError("heap input: cylinder_radius must be > 0");
}

struct DisjointSets {
  std::vector<std::uint32_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Bodies joined when two of their spheres' surfaces come within `gap`: a cell grid of cells at least as wide
// as the largest reach, each sphere checked against the 27 cells around it.
std::vector<std::uint8_t> heap_members(const HeapInput& in, double gap) {
  const std::size_t n = in.centres.size();
  const double largest = *std::max_element(in.radii.begin(), in.radii.end());
  const double cell = 2.0 * largest + gap;
  auto key = [&](const Vec3& x) {
    const auto c = (x / cell).array().floor().cast<std::int64_t>();
    return (static_cast<std::uint64_t>(c.x() & 0x1FFFFF) << 42) | (static_cast<std::uint64_t>(c.y() & 0x1FFFFF) << 21) |
           static_cast<std::uint64_t>(c.z() & 0x1FFFFF);
  };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  for (std::uint32_t s = 0; s < n; ++s) grid[key(in.centres[s])].push_back(s);

  DisjointSets sets(in.body_sizes.size());
  for (std::uint32_t s = 0; s < n; ++s) {
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(key(in.centres[s] + Vec3(dx, dy, dz) * cell));
          if (it == grid.end()) continue;
          for (std::uint32_t t : it->second) {
            if (t <= s) continue;
            const double reach = in.radii[s] + in.radii[t] + gap;
            if ((in.centres[s] - in.centres[t]).squaredNorm() <= reach * reach) sets.join(in.body[s], in.body[t]);
          }
        }
  }
  std::vector<std::uint8_t> seed_root(in.body_sizes.size(), 0);
  for (std::uint32_t s = 0; s < n; ++s) {
    const Vec3 q = in.centres[s] - in.axis_point;
    if (std::hypot(q.x(), q.y()) < in.cylinder_radius) seed_root[sets.find(in.body[s])] = 1;
  }
  std::vector<std::uint8_t> member(in.body_sizes.size(), 0);
  for (std::uint32_t b = 0; b < member.size(); ++b) member[b] = seed_root[sets.find(b)];
  return member;
}

// arctan(-slope) of the least-squares line through (x, y); NaN with under three points.
double slope_angle_deg(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 3) return std::numeric_limits<double>::quiet_NaN();
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n, my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    sxy += (x[k] - mx) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
  }
  if (!(sxx > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return degrees(std::atan(-sxy / sxx));
}

}  // namespace

HeapMeasurement measure_heap(const HeapInput& in, const HeapRule& rule) {
  check_input(in, rule);
  HeapMeasurement m;
  m.mean_size = std::accumulate(in.body_sizes.begin(), in.body_sizes.end(), 0.0) / in.body_sizes.size();
  const double unit = m.mean_size;
  const std::vector<std::uint8_t> member = heap_members(in, rule.gap_diameters * unit);
  // Bodies without spheres (none here normally) count as neither heap nor stray.
  std::vector<std::uint8_t> has_sphere(in.body_sizes.size(), 0);
  for (std::uint32_t b : in.body) has_sphere[b] = 1;
  for (std::size_t b = 0; b < member.size(); ++b) {
    if (!has_sphere[b]) continue;
    (member[b] ? m.heap_bodies : m.stray_bodies) += 1;
  }
  m.stray_bodies += in.absent_bodies;

  const int n = rule.directions;
  const double strip = rule.strip_half_width_diameters * unit;
  m.base_radii.assign(n, 0.0);
  std::vector<std::vector<double>> bin_top(n);  // highest top per bin of distance along the ray
  for (std::size_t s = 0; s < in.centres.size(); ++s) {
    if (!member[in.body[s]]) continue;
    const double top = in.centres[s].z() + in.radii[s] - in.floor_z;
    m.apex_height = std::max(m.apex_height, top);
    const Vec3 q = in.centres[s] - in.axis_point;
    for (int i = 0; i < n; ++i) {
      const double phi = 2.0 * kPi * i / n;
      const double along = q.x() * std::cos(phi) + q.y() * std::sin(phi);
      const double across = std::abs(-q.x() * std::sin(phi) + q.y() * std::cos(phi));
      if (along <= 0.0 || across > strip) continue;
      m.base_radii[i] = std::max(m.base_radii[i], along + in.radii[s]);
      const auto bin = static_cast<std::size_t>(along / unit);
      if (bin_top[i].size() <= bin) bin_top[i].resize(bin + 1, -1.0);
      bin_top[i][bin] = std::max(bin_top[i][bin], top);
    }
  }

  double radius_sum = 0.0;
  m.slope_fit_angles_deg.assign(n, std::numeric_limits<double>::quiet_NaN());
  double slope_sum = 0.0;
  int slope_count = 0;
  for (int i = 0; i < n; ++i) {
    radius_sum += m.base_radii[i];
    m.direction_angles_deg.push_back(m.base_radii[i] > 0.0 ? degrees(std::atan(m.apex_height / m.base_radii[i]))
                                                           : std::numeric_limits<double>::quiet_NaN());
    std::vector<double> x, y;
    for (std::size_t bin = 0; bin < bin_top[i].size(); ++bin) {
      const double centre = (bin + 0.5) * unit;
      if (bin_top[i][bin] < 0.0 || centre <= in.cylinder_radius || bin_top[i][bin] < 1.5 * unit) continue;
      x.push_back(centre);
      y.push_back(bin_top[i][bin]);
    }
    m.slope_fit_angles_deg[i] = slope_angle_deg(x, y);
    if (std::isfinite(m.slope_fit_angles_deg[i])) {
      slope_sum += m.slope_fit_angles_deg[i];
      ++slope_count;
    }
  }
  m.slope_fit_angle_deg = slope_count ? slope_sum / slope_count : std::numeric_limits<double>::quiet_NaN();
  m.angle_of_repose_deg = radius_sum > 0.0 ? degrees(std::atan(n * m.apex_height / radius_sum))
                                           : std::numeric_limits<double>::quiet_NaN();

  std::ostringstream why;
  const double bodies = static_cast<double>(m.heap_bodies + m.stray_bodies);
  if (static_cast<double>(m.heap_bodies) < rule.min_heap_fraction * bodies) {
    why << "only " << m.heap_bodies << " of " << m.heap_bodies + m.stray_bodies
        << " particles are in the heap (under " << rule.min_heap_fraction * 100.0 << "%): most rolled away";
  } else if (m.apex_height < rule.min_height_diameters * unit) {
    why << "the heap is " << m.apex_height / unit << " particle sizes high, under " << rule.min_height_diameters;
  } else {
    for (int i = 0; i < n; ++i) {
      if (m.base_radii[i] <= 0.0) {
        why << "direction " << i << " (" << 360.0 * i / n << " deg) has no heap particle within its strip";
        break;
      }
    }
  }
  m.reason = why.str();
  m.heap = m.reason.empty();
  return m;
}

}  // namespace ballast::engine

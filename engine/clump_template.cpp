/// Mass properties of a union of spheres: analytic when no two spheres overlap, else column integration.
#include "engine/clump_template.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

#include "engine/errors.hpp"

namespace ballast::engine {
namespace {

constexpr double kPi = std::numbers::pi;

/// Default resolution: cells across the smallest sphere's diameter. The measured worst case there is 0.09%
/// on the volume and 0.22% on the moments (bound kAccuracyConstant / n^2 below); templates of 30 spheres of
/// radii 0.3 to 1 measure about 0.01%.
constexpr int kDefaultCellsPerDiameter = 64;

/// At most this many grid columns (2^21, 1448 x 1448): about 0.1 s for 30 spheres. Only templates whose
/// extent exceeds about 20 smallest diameters reach it; the memory does not grow with the grid.
constexpr double kMaxColumns = 2097152.0;

/// Stated relative accuracy of volume and principal moments at n cells per smallest diameter: C / n^2.
/// Measured with this code against exact values: the largest of |error| n^2 over 2000 grid placements of a
/// single sphere, n = 4..192, is 3.7 for the volume and 9.2 for the moments; over random orientations of two
/// overlapping spheres (radius ratio 1 and 0.5, centre distances 0.02 R to 1.9 R) 2.5 and 5.7; for
/// randomly rotated 30-sphere templates against n = 512, 0.2 and 0.4. C = 10 covers all of them.
/// The error arises at each sphere's silhouette and is at most C / n_i^2 of that sphere's own volume
/// (n_i = 2 r_i / h), so sum_i C (h / 2 r_i)^2 V_i / V bounds it as well; that is the tighter figure when a
/// few tiny spheres set n (and the grid cap coarsens h), and C / n^2 is for ordinary templates.
constexpr double kAccuracyConstant = 10.0;

/// Moments of a body at unit density about a reference point: volume, first and second moments.
struct Moments {
  double volume = 0.0;
  Vec3 first = Vec3::Zero();                         ///< integral of r dV, m^4
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  ///< integral of r r^T dV, m^5
};

/// Fills volume, centre of mass, inertia about the centre of mass and the principal frame from the moments
/// about `reference`: I = tr(S) 1 - S, with S = S_ref - V c c^T the second moment about the centre of mass.
MassProperties finish(const Moments& m, const Vec3& reference) {
  MassProperties out;
  out.volume = m.volume;
  const Vec3 c = m.first / m.volume;
  out.centre_of_mass = reference + c;
  Eigen::Matrix3d s = m.second - m.volume * c * c.transpose();
  s = 0.5 * (s + s.transpose());
  out.inertia_per_density = s.trace() * Eigen::Matrix3d::Identity() - s;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(out.inertia_per_density);
  out.principal_moments = eig.eigenvalues();  // ascending
  out.principal_axes = eig.eigenvectors();
  // Eigenvectors come with arbitrary signs: make each axis point into its largest component's positive side
  // (a reproducible choice), then flip the last one if needed so that the frame is right-handed.
  for (int k = 0; k < 3; ++k) {
    Eigen::Index i = 0;
    out.principal_axes.col(k).cwiseAbs().maxCoeff(&i);
    if (out.principal_axes(i, k) < 0.0) out.principal_axes.col(k) *= -1.0;
  }
  if (out.principal_axes.determinant() < 0.0) out.principal_axes.col(2) *= -1.0;
  return out;
}

/// Disjoint spheres: V_i = 4/3 pi r^3, S_i = V_i (r^2/5 1 + c c^T) about the reference (a solid sphere's
/// second moment about its centre is V r^2/5 per axis; the c c^T term is the parallel-axis shift).
Moments disjoint_moments(const std::vector<TemplateSphere>& spheres, const Vec3& reference) {
  Moments m;
  for (const TemplateSphere& s : spheres) {
    const double v = 4.0 / 3.0 * kPi * s.radius * s.radius * s.radius;
    const Vec3 c = s.centre - reference;
    m.volume += v;
    m.first += v * c;
    m.second += v * (s.radius * s.radius / 5.0 * Eigen::Matrix3d::Identity() + c * c.transpose());
  }
  return m;
}

/// Integrals along z of 1, z and z^2 over the union of the chords through one column, m, m^2, m^3.
struct Chord {
  double length = 0.0, z1 = 0.0, z2 = 0.0;
};

/// A sphere as the column integration sees it from the current row x: centre (y, z) relative to the reference
/// point and the squared half-width w2 = r^2 - (x - x_c)^2 of its cross-section in the plane of the row.
struct RowDisc {
  double y, z, w2;
};

/// Union of the chords at y of the row's discs, integrated exactly along z: a sphere's chord is
/// z in [z_c - sqrt(q), z_c + sqrt(q)] with q = w2 - (y - y_c)^2; the chords are sorted and merged, so space
/// shared by overlapping spheres is counted once.
Chord union_chord(const std::vector<RowDisc>& discs, double y,
                  std::vector<std::pair<double, double>>& scratch) {
  scratch.clear();
  for (const RowDisc& d : discs) {
    const double dy = y - d.y;
    const double q = d.w2 - dy * dy;
    if (q > 0.0) {
      const double half = std::sqrt(q);
      scratch.emplace_back(d.z - half, d.z + half);
    }
  }
  Chord c;
  if (scratch.empty()) return c;
  std::sort(scratch.begin(), scratch.end());
  auto add = [&c](double a, double b) {
    c.length += b - a;
    c.z1 += 0.5 * (b * b - a * a);
    c.z2 += (b * b * b - a * a * a) / 3.0;
  };
  double lo = scratch[0].first, hi = scratch[0].second;
  for (std::size_t k = 1; k < scratch.size(); ++k) {
    if (scratch[k].first > hi) {
      add(lo, hi);
      lo = scratch[k].first;
      hi = scratch[k].second;
    } else {
      hi = std::max(hi, scratch[k].second);
    }
  }
  add(lo, hi);
  return c;
}

/// Moments about `reference` of the union of `spheres` (x-y bounding box of widths wx, wy centred on
/// `reference`, smallest radius r_min) by the centre-point rule on a grid of square columns n_asked across
/// the smallest diameter, each column integrated exactly along z; coarser if that would exceed kMaxColumns.
/// `n_used` returns the resolution used.
///
/// Why the plain centre-point rule and no sub-sampling of boundary columns: the chord length vanishes like a
/// square root at each silhouette, and on a uniform lattice the errors of the columns just inside it (which
/// overestimate: the chord is concave) and of those straddling it (which lose what their centre misses)
/// cancel on average; the error is an oscillating lattice term of order n^-2 with no bias. Sub-sampling only
/// the straddling columns removes one side of that balance and leaves a bias of order n^-1.5 (measured +0.07%
/// on the volume of a sphere at n = 48 with 4 x 4 sub-samples, against -0.01% on average without).
Moments column_moments(const std::vector<TemplateSphere>& spheres, const Vec3& reference, double wx,
                       double wy, double r_min, double n_asked, double& n_used) {
  double h = 2.0 * r_min / n_asked;
  if (std::ceil(wx / h) * std::ceil(wy / h) > kMaxColumns) {
    h = std::sqrt(wx * wy / kMaxColumns);
    while (std::ceil(wx / h) * std::ceil(wy / h) > kMaxColumns) h *= 1.001;
  }
  n_used = 2.0 * r_min / h;
  const int nx = std::max(1, static_cast<int>(std::ceil(wx / h)));
  const int ny = std::max(1, static_cast<int>(std::ceil(wy / h)));
  const double area = h * h;

  std::vector<Vec3> centres;
  centres.reserve(spheres.size());
  for (const TemplateSphere& s : spheres) centres.push_back(s.centre - reference);

  Moments m;
  std::vector<RowDisc> discs;
  discs.reserve(spheres.size());
  std::vector<std::pair<double, double>> scratch;
  scratch.reserve(spheres.size());
  for (int ix = 0; ix < nx; ++ix) {
    const double x = (ix - 0.5 * (nx - 1)) * h;  // column centres, the grid centred on the bounding box
    discs.clear();
    double y_lo = 0.0, y_hi = 0.0;
    for (std::size_t i = 0; i < spheres.size(); ++i) {
      const double dx = x - centres[i].x();
      const double w2 = spheres[i].radius * spheres[i].radius - dx * dx;
      if (w2 <= 0.0) continue;
      const double w = std::sqrt(w2);
      y_lo = discs.empty() ? centres[i].y() - w : std::min(y_lo, centres[i].y() - w);
      y_hi = discs.empty() ? centres[i].y() + w : std::max(y_hi, centres[i].y() + w);
      discs.push_back({centres[i].y(), centres[i].z(), w2});
    }
    if (discs.empty()) continue;
    // Only the columns whose centre lies within the row's extent in y can hold anything.
    const int iy0 = std::max(0, static_cast<int>(std::floor(y_lo / h + 0.5 * (ny - 1))));
    const int iy1 = std::min(ny - 1, static_cast<int>(std::ceil(y_hi / h + 0.5 * (ny - 1))));
    for (int iy = iy0; iy <= iy1; ++iy) {
      const double y = (iy - 0.5 * (ny - 1)) * h;
      const Chord c = union_chord(discs, y, scratch);
      if (c.length == 0.0) continue;
      const double l = area * c.length, z1 = area * c.z1, z2 = area * c.z2;
      m.volume += l;
      m.first += Vec3(x * l, y * l, z1);
      m.second(0, 0) += x * x * l;
      m.second(1, 1) += y * y * l;
      m.second(2, 2) += z2;
      m.second(0, 1) += x * y * l;
      m.second(0, 2) += x * z1;
      m.second(1, 2) += y * z1;
    }
  }
  m.second(1, 0) = m.second(0, 1);
  m.second(2, 0) = m.second(0, 2);
  m.second(2, 1) = m.second(1, 2);
  return m;
}

}  // namespace

MassProperties union_mass_properties(const std::vector<TemplateSphere>& spheres, int cells_per_diameter) {
  if (spheres.empty()) throw SceneError("clump template: no spheres");
  if (cells_per_diameter < 0) {
    throw SceneError("clump template: cells_per_diameter " + std::to_string(cells_per_diameter) +
                     " must be >= 0 (0 for the default)");
  }
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    if (!spheres[i].centre.allFinite()) {
      throw SceneError("clump template: sphere " + std::to_string(i) + " has a non-finite centre");
    }
    if (!(spheres[i].radius > 0.0) || !std::isfinite(spheres[i].radius)) {
      throw SceneError("clump template: sphere " + std::to_string(i) + " has radius " +
                       std::to_string(spheres[i].radius) + " (must be > 0)");
    }
  }

  // Drop spheres lying wholly inside another (|c_i - c_j| + r_i <= r_j): they add nothing to the union.
  // Taking the spheres largest first means a container is always kept before what it contains.
  std::vector<std::size_t> order(spheres.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return spheres[a].radius > spheres[b].radius; });
  std::vector<bool> keep(spheres.size(), false);
  for (const std::size_t i : order) {
    bool inside = false;
    for (std::size_t j = 0; j < spheres.size() && !inside; ++j) {
      inside =
          keep[j] && (spheres[i].centre - spheres[j].centre).norm() + spheres[i].radius <= spheres[j].radius;
    }
    keep[i] = !inside;
  }
  std::vector<TemplateSphere> kept;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    if (keep[i]) kept.push_back(spheres[i]);
  }

  // Moments are summed about the centre of the bounding box, which keeps the shift to the centre of mass
  // (S - V c c^T) free of cancellation for templates placed far from their own origin.
  Vec3 lo = kept[0].centre - Vec3::Constant(kept[0].radius);
  Vec3 hi = kept[0].centre + Vec3::Constant(kept[0].radius);
  double r_min = kept[0].radius;
  for (const TemplateSphere& s : kept) {
    lo = lo.cwiseMin(s.centre - Vec3::Constant(s.radius));
    hi = hi.cwiseMax(s.centre + Vec3::Constant(s.radius));
    r_min = std::min(r_min, s.radius);
  }
  const Vec3 reference = 0.5 * (lo + hi);

  bool overlap = false;
  for (std::size_t i = 0; i < kept.size() && !overlap; ++i) {
    for (std::size_t j = i + 1; j < kept.size() && !overlap; ++j) {
      overlap = (kept[i].centre - kept[j].centre).norm() < kept[i].radius + kept[j].radius;
    }
  }
  if (!overlap) {
    MassProperties out = finish(disjoint_moments(kept, reference), reference);
    out.relative_accuracy = 0.0;  // exact up to rounding
    return out;
  }

  double n_used = 0.0;
  const Moments m =
      column_moments(kept, reference, hi.x() - lo.x(), hi.y() - lo.y(), r_min,
                     cells_per_diameter > 0 ? cells_per_diameter : kDefaultCellsPerDiameter, n_used);
  MassProperties out = finish(m, reference);
  // h / 2 = r_min / n_used; see kAccuracyConstant.
  double per_sphere = 0.0;
  for (const TemplateSphere& s : kept) per_sphere += 4.0 / 3.0 * kPi * s.radius * r_min * r_min / m.volume;
  out.relative_accuracy = std::min(1.0, kAccuracyConstant / (n_used * n_used) * std::min(1.0, per_sphere));
  return out;
}

}  // namespace ballast::engine

namespace ballast::engine {

Vec3 principal_extents(const std::vector<TemplateSphere>& spheres, const MassProperties& mass) {
  Vec3 extents;
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3 direction = mass.principal_axes.col(axis);
    double low = std::numeric_limits<double>::max(), high = std::numeric_limits<double>::lowest();
    for (const TemplateSphere& s : spheres) {
      const double along = direction.dot(s.centre - mass.centre_of_mass);
      low = std::min(low, along - s.radius);
      high = std::max(high, along + s.radius);
    }
    extents[axis] = high - low;
  }
  return extents;
}

double bounding_radius(const std::vector<TemplateSphere>& spheres, const MassProperties& mass) {
  double bound = 0.0;
  for (const TemplateSphere& s : spheres) bound = std::max(bound, (s.centre - mass.centre_of_mass).norm() + s.radius);
  return bound;
}

double sieve_size(const std::vector<TemplateSphere>& spheres, const MassProperties& mass) {
  Vec3 e = principal_extents(spheres, mass);
  std::sort(e.data(), e.data() + 3);
  return e[1];
}

}  // namespace ballast::engine

#include "engine/kernel/leapfrog.h"

#include <algorithm>
#include <cmath>

#include "engine/common/vec3.h"
#include "engine/kernel/lane_sqrt.h"

namespace brisance {

namespace {

constexpr int kDriftChunk = 32;

/// Below this |φ|² the series of rotation_quat is exact to double precision.
constexpr double kSeriesAngle2 = 4e-4;

/// exp(φ/2) as a unit quaternion by its series, for a2 = |φ|² < kSeriesAngle2 (|φ| < 0.02 rad,
/// any time step): cos(|φ|/2) and sin(|φ|/2)/|φ| in |φ|², cut after the |φ|⁸ term (next term
/// below 1e-20), instead of the square root and the sincos call.
[[gnu::always_inline]] inline Quat rotation_quat_series(const Vec3& phi, double a2) {
  const double h2 = 0.25 * a2;  // (|φ|/2)²
  const double c = 1 + h2 * (-1.0 / 2 + h2 * (1.0 / 24 + h2 * (-1.0 / 720 + h2 * (1.0 / 40320))));
  const double s =
      0.5 * (1 + h2 * (-1.0 / 6 + h2 * (1.0 / 120 + h2 * (-1.0 / 5040 + h2 * (1.0 / 362880)))));
  return {c, s * phi.x, s * phi.y, s * phi.z};
}

/// The drifted orientation of particle i, scalar (lanes past the series' range).
Quat drifted_orientation(const ParticleStore& p, std::size_t i, double dt) {
  const Vec3 phi = dt * Vec3{p.wx[i], p.wy[i], p.wz[i]};
  const double a2 = dot(phi, phi);
  const Quat r = a2 < kSeriesAngle2 ? rotation_quat_series(phi, a2) : quat_from_rotation_vector(phi);
  return normalized(r * p.orientation(i));
}

struct OrientationLanes {
  double w[kDriftChunk], x[kDriftChunk], y[kDriftChunk], z[kDriftChunk];
  double norm[kDriftChunk];  ///< |q|², then |q|
  double angle2[kDriftChunk];  ///< |Δt ω|²
};

/// Lane l: the orientation q rotated by exp(Δt ω) (the series form), unnormalized, with |q|²
/// and |Δt ω|². A function of its own: locals of aggregate type declared in an `omp simd` loop
/// body become per-lane arrays that GCC then fails to vectorize.
[[gnu::always_inline]] inline void rotated_lane(const Vec3& w, const Quat& q0, double dt, int l,
                                                OrientationLanes& o) {
  const Vec3 phi = dt * w;
  const double a2 = dot(phi, phi);
  // World-frame angular velocity: q ← exp(Δt ω) ⊗ q.
  const Quat q = rotation_quat_series(phi, a2) * q0;
  o.w[l] = q.w; o.x[l] = q.x; o.y[l] = q.y; o.z[l] = q.z;
  o.norm[l] = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  o.angle2[l] = a2;
}

}  // namespace

// AVX2 without FMA (no contraction: the bits of the portable clone), as the beam chunk.
__attribute__((target_clones("avx2", "default"))) void drift_particles(ParticleStore& p,
                                                                        std::size_t b0,
                                                                        std::size_t b1, double dt) {
#pragma omp simd
  for (std::size_t i = b0; i < b1; ++i) {
    p.px[i] += dt * p.vx[i];
    p.py[i] += dt * p.vy[i];
    p.pz[i] += dt * p.vz[i];
  }
  OrientationLanes o;
  for (std::size_t c0 = b0; c0 < b1; c0 += kDriftChunk) {
    const int count = static_cast<int>(std::min<std::size_t>(kDriftChunk, b1 - c0));
#pragma omp simd
    for (int l = 0; l < count; ++l)
      rotated_lane(Vec3{p.wx[c0 + l], p.wy[c0 + l], p.wz[c0 + l]},
                   Quat{p.qw[c0 + l], p.qx[c0 + l], p.qy[c0 + l], p.qz[c0 + l]}, dt, l, o);
    square_roots(o.norm, count);
#pragma omp simd
    for (int l = 0; l < count; ++l) {
      const double n = o.norm[l];
      o.w[l] = o.w[l] / n; o.x[l] = o.x[l] / n; o.y[l] = o.y[l] / n; o.z[l] = o.z[l] / n;
    }
    // Angles past the series (or not finite) take the exact form, from the stored orientation.
    for (int l = 0; l < count; ++l)
      if (!(o.angle2[l] < kSeriesAngle2)) {
        const Quat q = drifted_orientation(p, c0 + l, dt);
        o.w[l] = q.w; o.x[l] = q.x; o.y[l] = q.y; o.z[l] = q.z;
      }
    // A particle that does not spin keeps its orientation as it is (no renormalization).
#pragma omp simd
    for (int l = 0; l < count; ++l) {
      const std::size_t i = c0 + l;
      const bool still = (p.wx[i] == 0) & (p.wy[i] == 0) & (p.wz[i] == 0);
      p.qw[i] = still ? p.qw[i] : o.w[l];
      p.qx[i] = still ? p.qx[i] : o.x[l];
      p.qy[i] = still ? p.qy[i] : o.y[l];
      p.qz[i] = still ? p.qz[i] : o.z[l];
    }
  }
}

__attribute__((target_clones("avx2", "default"))) void undamped_half_kicks(ParticleStore& p,
                                                                            std::size_t b0,
                                                                            std::size_t b1,
                                                                            double h) {
  bool all_free = true;  // no particle of zero inverse mass or inertia in the block
  for (std::size_t i = b0; i < b1; ++i) all_free &= (p.inv_mass[i] != 0) & (p.inv_inertia[i] != 0);
  if (all_free) {
#pragma omp simd
    for (std::size_t i = b0; i < b1; ++i) {
      const double im = p.inv_mass[i], ii = p.inv_inertia[i];
      p.vx[i] += h * im * p.fx[i]; p.vy[i] += h * im * p.fy[i]; p.vz[i] += h * im * p.fz[i];
      p.wx[i] += h * ii * p.tx[i]; p.wy[i] += h * ii * p.ty[i]; p.wz[i] += h * ii * p.tz[i];
    }
    return;
  }
  for (std::size_t i = b0; i < b1; ++i) {
    const double im = p.inv_mass[i], ii = p.inv_inertia[i];
    if (im == 0) p.vx[i] = p.vy[i] = p.vz[i] = 0;
    if (ii == 0) p.wx[i] = p.wy[i] = p.wz[i] = 0;
    if (im == 0 && ii == 0) continue;  // held at rest
    p.vx[i] += h * im * p.fx[i]; p.vy[i] += h * im * p.fy[i]; p.vz[i] += h * im * p.fz[i];
    p.wx[i] += h * ii * p.tx[i]; p.wy[i] += h * ii * p.ty[i]; p.wz[i] += h * ii * p.tz[i];
  }
}

}  // namespace brisance

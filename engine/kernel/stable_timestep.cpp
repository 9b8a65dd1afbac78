#include "engine/kernel/stable_timestep.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "engine/kernel/beam_forces.h"
#include "engine/kernel/bond_damping.h"
#include "engine/kernel/frequency_bound.h"

namespace brisance {

namespace {

struct LanczosEstimate {
  double lambda_max = 0;
  int iterations = 0;
};

/// Largest eigenvalue of s·A·s (s = M^(-1/2) as a diagonal, A symmetric, applied by `apply`),
/// by Lanczos iteration from a random start.
/// `poll(fraction)` is called before every iteration (progress and cancellation).
template <class Apply, class Poll>
LanczosEstimate largest_eigenvalue(const std::vector<double>& s, Apply&& apply, int max_iterations,
                                   std::uint64_t seed, Poll&& poll) {
  const std::size_t dof = s.size();
  LanczosEstimate out;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(dof), v_prev(dof, 0.0), w(dof), x(dof), y;
  double nrm = 0;
  for (std::size_t k = 0; k < dof; ++k) {
    v[k] = s[k] > 0 ? u(rng) : 0.0;
    nrm += v[k] * v[k];
  }
  nrm = std::sqrt(nrm);
  for (double& e : v) e /= nrm;
  std::vector<double> alpha, beta;
  double beta_prev = 0;
  const int iters = static_cast<int>(std::min<std::size_t>(max_iterations, dof));
  for (int it = 0; it < iters; ++it) {
    poll(static_cast<double>(it) / iters);
    for (std::size_t k = 0; k < dof; ++k) x[k] = s[k] * v[k];
    apply(x, y);
    double a = 0;
    for (std::size_t k = 0; k < dof; ++k) {
      w[k] = s[k] * y[k] - beta_prev * v_prev[k];
      a += w[k] * v[k];
    }
    double b = 0;
    for (std::size_t k = 0; k < dof; ++k) {
      w[k] -= a * v[k];
      b += w[k] * w[k];
    }
    b = std::sqrt(b);
    alpha.push_back(a);
    ++out.iterations;
    if (b < 1e-12 * std::abs(a)) break;  // invariant subspace: the Ritz values are exact
    beta.push_back(b);
    v_prev.swap(v);
    for (std::size_t k = 0; k < dof; ++k) v[k] = w[k] / b;
    beta_prev = b;
  }
  const Eigen::Index mdim = static_cast<Eigen::Index>(alpha.size());
  Eigen::VectorXd diag = Eigen::Map<Eigen::VectorXd>(alpha.data(), mdim);
  Eigen::VectorXd sub(std::max<Eigen::Index>(mdim - 1, 0));
  for (Eigen::Index k = 0; k + 1 < mdim; ++k) sub[k] = beta[k];
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
  es.computeFromTridiagonal(diag, sub, Eigen::EigenvaluesOnly);
  out.lambda_max = es.eigenvalues().maxCoeff();
  return out;
}

double largest_inverse_mass(const ParticleStore& p) {
  double inv_m_max = 0;
  for (std::size_t i = 0; i < p.size(); ++i) inv_m_max = std::max(inv_m_max, p.inv_mass[i]);
  return inv_m_max;
}

/// The crushed zone's mode (stable_timestep.h): ω² = 8 k/m_min, damped with ζ_c = 2ζ.
double crushed_zone_omega_rad_s(double inv_m_max, double stiffness_N_m, double damping_ratio) {
  const double zeta = 2.0 * damping_ratio;
  return std::sqrt(8.0 * stiffness_N_m * inv_m_max) / (std::sqrt(1.0 + zeta * zeta) - zeta);
}

}  // namespace

StableTimestep stable_timestep(const Model& m, const Adjacency& adj, double contact_stiffness_N_m,
                               double contact_damping_ratio, const StageMonitor& monitor,
                               int max_iterations, std::uint64_t seed) {
  const ParticleStore& p = m.particles;
  const std::size_t n = p.size();
  const std::size_t dof = 6 * n;
  StableTimestep out;
  const double inv_m_max = largest_inverse_mass(p);
  // A freed particle pressed by up to six neighbours of equal mass: Gershgorin, ω² ≤ 2·6·k/m.
  out.omega_contact_rad_s = std::sqrt(12.0 * contact_stiffness_N_m * inv_m_max);
  out.omega_crushed_zone_rad_s =
      crushed_zone_omega_rad_s(inv_m_max, contact_stiffness_N_m, contact_damping_ratio);
  // Stage "timestep": the bound's pass is the first third, each Lanczos run a share of the rest.
  out.omega_beams_bound_rad_s = beam_frequency_bound_rad_s(m, adj, [&](double f) {
    monitor.poll("timestep", f / 3);
  });
  // Scaling s = M^(-1/2); clamped (fixed) DOFs get 0, which removes them from the operator.
  std::vector<double> s(dof);
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) s[6 * i + a] = std::sqrt(p.inv_mass[i]);
    for (int a = 3; a < 6; ++a) s[6 * i + a] = std::sqrt(p.inv_inertia[i]);
  }
  const bool any_beam = m.beams.count_intact() > 0;
  if (out.omega_beams_bound_rad_s <= out.omega_contact_rad_s) {
    // The contact mode is stiffer than any beam mode can be: it sets the step, exactly as it
    // would after Lanczos (whose estimate lies below the bound).
    out.omega_beams_rad_s = out.omega_beams_bound_rad_s;
  } else if (any_beam) {
    const LanczosEstimate k = largest_eigenvalue(
        s, [&](const std::vector<double>& x, std::vector<double>& y) {
          apply_linear_stiffness(m, adj, x, y);
        }, max_iterations, seed, [&](double f) { monitor.poll("timestep", (1 + f) / 3); });
    out.omega_beams_rad_s = std::sqrt(std::max(k.lambda_max, 0.0));
    out.lanczos_iterations = k.iterations;
  }
  if (any_beam && m.material.bond_damping_per_s > 0) {
    const LanczosEstimate c = largest_eigenvalue(
        s, [&](const std::vector<double>& x, std::vector<double>& y) {
          apply_bond_damping(m, adj, x, y);
        }, max_iterations, seed, [&](double f) { monitor.poll("timestep", (2 + f) / 3); });
    out.bond_damping_rate_per_s = std::max(c.lambda_max, 0.0);
  }
  const double omega = std::max(out.omega_beams_rad_s, out.omega_contact_rad_s);
  out.dt_crit_s = omega > 0 ? 2.0 / omega : 0.0;
  if (omega > 0 && out.bond_damping_rate_per_s > 0) {
    // The leapfrog with a damping force at the half-step velocity is stable for
    // ω²Δt² + 2γΔt < 4 (mode of frequency ω and damping rate γ = c/m); the largest ω and γ
    // together bound every mode: Δt < (2/ω)(√(1 + r²) − r), r = γ/(2ω).
    const double r = out.bond_damping_rate_per_s / (2.0 * omega);
    out.dt_crit_s *= std::sqrt(1.0 + r * r) - r;
  }
  monitor.poll("timestep", 1.0);
  return out;
}

}  // namespace brisance

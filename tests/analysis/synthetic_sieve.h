#pragma once
// Synthetic sieving tables with a fine/intermediate break at a known size, written without any
// of the fitting code: the mass of a piecewise power law n(s) is integrated per sieve bin,
// boulders are added at the top, the bin masses get weighing noise and counting (Poisson) noise
// of a sample of finite mass, and MPF is printed to 3 significant digits like the thesis's
// tables. Random numbers come from std::mt19937_64 with hand-written transforms, so a seed gives
// the same table on every platform.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace brisance::analysis::testing {

struct SieveSpec {
  std::vector<double> mesh_mm;   ///< ascending; the first is x_min (s = (x/x_min)³)
  double break_mm = 1;           ///< fine power law below, intermediate above
  double fine_exponent = 5.0 / 3, inter_exponent = 5.0 / 3;  ///< n ∝ s^-exponent
  double offset = 0.3;           ///< intermediate / fine at the break (1: a kink, no offset)
  double cutoff_mm = 50;         ///< exponential cut-off of the intermediate term, e^{-s/s_i}
  double boulder_fraction = 0.4; ///< mass added as boulders near the top mesh
  double sample_mass_g = 1e4;    ///< for the counting noise
  double weighing_sd = 0.04;     ///< relative noise of a bin mass with many fragments
  double density_g_mm3 = 2.5e-3;
};

struct SyntheticSieve {
  SieveSpec spec;
  std::string family;  ///< mesh series
  std::vector<std::pair<double, double>> rows;  ///< mesh_mm, mpf_percent
  std::string csv() const {
    std::ostringstream o;
    o.precision(10);
    o << "mesh_mm,mpf_percent\n";
    for (const auto& [x, f] : rows) o << x << "," << f << "\n";
    return o.str();
  }
};

class SieveRng {
 public:
  explicit SieveRng(std::uint64_t seed) : g_(seed) {}
  double uniform() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  double log_uniform(double a, double b) { return std::exp(uniform(std::log(a), std::log(b))); }
  double normal() {  // Box–Muller
    const double u1 = 1 - uniform(), u2 = uniform();
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
  }
  std::uint64_t poisson(double mu) {  // Knuth; used for means below 20 only
    const double L = std::exp(-mu);
    std::uint64_t k = 0;
    for (double p = uniform(); p > L; p *= uniform()) ++k;
    return k;
  }
  std::uint64_t below(std::uint64_t n) { return g_() % n; }

 private:
  std::mt19937_64 g_;
};

inline double round_to(double v, int digits) {
  std::ostringstream o;
  o.precision(digits);
  o << v;
  return std::stod(o.str());
}

/// MPF table of `spec` with noise from `seed`.
inline SyntheticSieve make_sieve(const SieveSpec& spec, std::uint64_t seed) {
  SyntheticSieve out;
  out.spec = spec;
  SieveRng rng(seed);
  const auto& mesh = spec.mesh_mm;
  const double x0 = mesh.front();
  auto s_of = [&](double x) { return std::pow(x / x0, 3); };
  const double sb = s_of(spec.break_mm), si = s_of(spec.cutoff_mm);
  const double a1 = spec.fine_exponent, a2 = spec.inter_exponent;
  const double C2 = spec.offset * std::pow(sb, a2 - a1);  // C1 = 1
  // Mass per ln s: n(s) s · s.
  auto mass_density = [&](double u) {
    const double s = std::exp(u);
    const double n = s < sb ? std::pow(s, -a1) : C2 * std::pow(s, -a2) * std::exp(-s / si);
    return n * s * s;
  };
  auto simpson = [&](double s_lo, double s_hi) {
    const int n = 64;
    const double a = std::log(s_lo), b = std::log(s_hi), h = (b - a) / n;
    double sum = mass_density(a) + mass_density(b);
    for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * mass_density(a + i * h);
    return sum * h / 3;
  };
  auto bin_mass = [&](double s_lo, double s_hi) {
    if (s_lo < sb && sb < s_hi) return simpson(s_lo, sb) + simpson(sb, s_hi);
    return simpson(s_lo, s_hi);
  };
  const std::size_t M = mesh.size();
  std::vector<double> dm(M);
  double total = 0;
  for (std::size_t j = 0; j < M; ++j) {
    const double lo = j == 0 ? 0.05 : s_of(mesh[j - 1]);
    dm[j] = bin_mass(lo, s_of(mesh[j]));
    total += dm[j];
  }
  // Boulders: mass ∝ s e^{-s/s_bo} ds (a gamma(2) shape) with s_bo a third of the top size.
  const double s_top = s_of(mesh.back()), s_bo = s_top / 3;
  auto boulder_cdf = [&](double s) { return 1 - std::exp(-s / s_bo) * (1 + s / s_bo); };
  const double b_norm = boulder_cdf(s_top);
  for (std::size_t j = 0; j < M; ++j) {
    const double lo = j == 0 ? 0 : s_of(mesh[j - 1]);
    const double b = (boulder_cdf(s_of(mesh[j])) - boulder_cdf(lo)) / b_norm;
    dm[j] = dm[j] / total * (1 - spec.boulder_fraction) + b * spec.boulder_fraction;
  }
  // Noise: weighing error plus counting error of the fragments in each bin.
  for (std::size_t j = 0; j < M; ++j) {
    const double x_mid = j == 0 ? mesh[0] / 2 : std::sqrt(mesh[j - 1] * mesh[j]);
    const double m_frag = spec.density_g_mm3 * std::numbers::pi / 6 * x_mid * x_mid * x_mid;
    const double count = std::max(dm[j] * spec.sample_mass_g / m_frag, 1e-12);
    if (count < 20) {
      dm[j] = static_cast<double>(rng.poisson(count)) * m_frag / spec.sample_mass_g;
    } else {
      const double sd = std::sqrt(spec.weighing_sd * spec.weighing_sd + 1 / count);
      dm[j] *= std::exp(sd * rng.normal() - sd * sd / 2);
    }
  }
  double cum = 0, sum = 0;
  for (double v : dm) sum += v;
  double prev = 0;
  for (std::size_t j = 0; j < M; ++j) {
    cum += dm[j];
    double f = j + 1 == M ? 100 : 100 * cum / sum;
    if (f < 100) f = round_to(f, 3);
    f = std::max(f, prev);
    out.rows.emplace_back(mesh[j], f);
    prev = f;
  }
  return out;
}

inline std::vector<double> geometric_mesh(double lo, double hi, double ratio) {
  std::vector<double> m{lo};
  while (m.back() * ratio <= hi * 1.0001) m.push_back(m.back() * ratio);
  return m;
}

/// A table of realistic but random shape: x_min 0.0005–0.1 mm, top 30–400 mm, one of six mesh
/// series (ratio 2, ratio √2, ISO R20/3 full or every other, the E1 laboratory series, or a
/// laser-diffraction range up to 0.04 mm followed by sieves), the break log-uniform in
/// 0.1–10 mm, one in five with crushing fines (a kink, exponent 2.0–2.5) and the others with
/// branching-merging fines (1.55–1.8) and an offset of 0.12–0.5; at least 3 fine bins and 4
/// intermediate bins below half the cut-off.
inline SyntheticSieve make_random_sieve(std::uint64_t seed) {
  static const std::vector<double> iso = {0.02, 0.032, 0.045, 0.063, 0.09, 0.125, 0.18, 0.25,
                                          0.355, 0.5, 0.71, 1, 1.4, 2, 2.8, 4, 5.6, 8, 11.2,
                                          16, 22.4, 31.5, 45, 63, 90, 125, 180, 250, 355};
  static const std::vector<double> lab = {0.04, 0.1, 0.25, 0.5, 1, 2, 3.15, 4, 5, 6.3, 8, 10,
                                          12.5, 14, 16, 18, 20, 25, 31.5, 40, 50, 63, 80, 100,
                                          125, 160, 200, 250, 315, 400};
  static const char* names[] = {"ratio 2", "ratio 1.41", "ISO R20/3", "ISO R20/3 every other",
                                "laboratory", "laser diffraction + sieves"};
  SieveRng rng(seed);
  for (;;) {
    SieveSpec sp;
    double x_min = rng.log_uniform(0.0005, 0.1);
    const double top = rng.log_uniform(30, 400);
    const std::uint64_t fam = rng.below(6);
    auto tail_of = [&](const std::vector<double>& series, std::size_t step, double after) {
      std::vector<double> m;
      for (std::size_t i = 0; i < series.size(); i += step)
        if (series[i] > after * 1.3 && series[i] <= top) m.push_back(series[i]);
      return m;
    };
    std::vector<double> mesh;
    if (fam == 0) mesh = geometric_mesh(x_min, top, 2.0);
    if (fam == 1) mesh = geometric_mesh(x_min, top, std::sqrt(2.0));
    if (fam == 2 || fam == 3 || fam == 4) {
      mesh = {x_min};
      for (double m : tail_of(fam == 4 ? lab : iso, fam == 3 ? 2 : 1, x_min)) mesh.push_back(m);
    }
    if (fam == 5) {
      x_min = rng.log_uniform(0.0004, 0.002);
      mesh = geometric_mesh(x_min, 0.04, rng.log_uniform(1.15, 1.5));
      for (double m : tail_of(iso, 2, mesh.back())) mesh.push_back(m);
    }
    for (double& m : mesh) m = round_to(m, 6);
    sp.mesh_mm = mesh;
    sp.break_mm = rng.log_uniform(0.1, 10);
    sp.inter_exponent = rng.uniform(1.55, 1.8);
    if (rng.uniform() < 0.2) {
      sp.fine_exponent = rng.uniform(2.0, 2.5);
      sp.offset = 1;
    } else {
      sp.fine_exponent = rng.uniform(1.55, 1.8);
      sp.offset = rng.log_uniform(0.12, 0.5);
    }
    sp.cutoff_mm = rng.uniform(0.15, 0.5) * mesh.back();
    sp.boulder_fraction = rng.uniform(0.2, 0.7);
    sp.sample_mass_g = rng.log_uniform(1e3, 3e4);
    sp.weighing_sd = rng.uniform(0.02, 0.08);
    std::size_t n_fine = 0, n_inter = 0;
    for (std::size_t j = 0; j < mesh.size(); ++j) {
      if (mesh[j] <= sp.break_mm) ++n_fine;
      if (j > 0 && mesh[j - 1] >= sp.break_mm && mesh[j] <= sp.cutoff_mm / 2) ++n_inter;
    }
    if (n_fine < 3 || n_inter < 4) continue;
    SyntheticSieve t = make_sieve(sp, rng.below(1ull << 62));
    t.family = names[fam];
    return t;
  }
}

}  // namespace brisance::analysis::testing

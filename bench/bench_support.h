#pragma once
// Shared by the benchmarks: the STREAM-like triad probe (the memory-bandwidth limit, measured in
// the same run as the kernel numbers it is compared with), the bytes a pass moves per particle
// counted from the data layout's own accessors (so the counts follow layout changes), and the
// two test lattices: an intact FCC block and one with 30 % of its beams broken.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "engine/kernel/beam_forces.h"
#include "engine/kernel/contacts.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/model/model.h"
#include "engine/verify/test_models.h"

namespace brisance::bench {

/// Triad arrays: 3 × 2²⁶ doubles = 1.5 GiB, three times the 480 MiB L3 this VM reports, so the
/// probe measures DRAM and not cache.
inline constexpr std::size_t kTriadLength = std::size_t{1} << 26;

/// Best of `reps` triads a[i] = b[i] + s·c[i], GB/s (2 reads + 1 write counted, as STREAM).
inline double measure_triad_GB_s(int threads, std::size_t n = kTriadLength, int reps = 5) {
  omp_set_num_threads(threads);
  std::vector<double> a(n), b(n), c(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {  // first touch by the threads that use the pages
    a[i] = 0.0;
    b[i] = 1.0;
    c[i] = 2.0;
  }
  const double s = 3.0;
  double best_s = 1e30;
  for (int r = 0; r < reps; ++r) {
    const double t0 = omp_get_wtime();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
    best_s = std::min(best_s, omp_get_wtime() - t0);
  }
  return 3.0 * sizeof(double) * static_cast<double>(n) / best_s / 1e9;
}

/// Triad bandwidth for `threads`, measured once per process and thread count.
inline double triad_GB_s(int threads) {
  static std::map<int, double> cache;
  auto it = cache.find(threads);
  if (it == cache.end()) it = cache.emplace(threads, measure_triad_GB_s(threads)).first;
  return it->second;
}

/// Counters every benchmark reports: items/s under `rate_name` (particle-steps/s for the kernel),
/// the bytes one item moves, the triad limit of the same run and achieved/limit. `of_triad` is a rate counter whose value
/// is bytes moved / triad bytes per second, so its rate is achieved bandwidth / triad bandwidth.
inline void report_throughput(benchmark::State& state, double particles, double bytes_per_particle,
                              int threads, const char* rate_name = "particle_steps_per_s") {
  const double triad = triad_GB_s(threads);
  const double moved = particles * bytes_per_particle * static_cast<double>(state.iterations());
  state.counters["items"] = particles;
  state.counters["threads"] = threads;
  state.counters[rate_name] =
      benchmark::Counter(particles * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["bytes_per_item"] = bytes_per_particle;
  state.counters["GB_s"] = benchmark::Counter(moved / 1e9, benchmark::Counter::kIsRate);
  state.counters["triad_GB_s"] = triad;
  state.counters["of_triad"] = benchmark::Counter(moved / (triad * 1e9), benchmark::Counter::kIsRate);
}

template <class V>
constexpr std::size_t elem(const V&) {
  return sizeof(typename V::value_type);
}

// The kernel's layout is being reworked (helper "kernel", engine/kernel): the beam pass either
// writes one result per beam that a gather then sums per particle (compute_beam_pass +
// BeamResults + a CSR adjacency), or sums per particle in the pass itself (beam_pass over the
// adjacency's owner blocks, no per-beam buffer). The counts below detect which one is compiled
// and count what that kernel streams, from the layout's own accessors.

/// True when the kernel has the fused pass beam_pass(model, adjacency, fracture, k_n).
template <class A>
concept FusedBeamPass = requires(Model& m, const A& a) { beam_pass(m, a, true, 0.0); };

/// Bytes of the particle → beam adjacency, per particle.
template <class A>
double adjacency_bytes_per_particle(const A& a, std::size_t n) {
  if constexpr (requires { a.bytes(); }) {
    return static_cast<double>(a.bytes()) / static_cast<double>(n);
  } else {  // CSR: offsets, beam ids, end flags
    return static_cast<double>(a.offset.size() * elem(a.offset) + a.beam.size() * elem(a.beam) +
                               a.is_i_end.size() * elem(a.is_i_end)) /
           static_cast<double>(n);
  }
}

/// Per-beam result bytes the step writes and reads back (0 for the fused pass).
template <class A>
constexpr std::size_t step_beam_result_bytes() {
  return FusedBeamPass<A> ? 0 : BeamResults::bytes_per_beam();
}

/// Bytes a full step streams per particle if every array it touches is read or written once:
/// the particle arrays, the particle's share of beams (with their per-beam results when the
/// kernel stores them), and the adjacency. Contact lists (free surface only) are not counted.
template <class A>
double step_bytes_per_particle(const Model& m, const A& adj) {
  const double n = static_cast<double>(m.particles.size());
  const double beams = static_cast<double>(m.beams.size());
  return ParticleStore::bytes_per_particle() +
         beams / n * static_cast<double>(BeamStore::bytes_per_beam() + step_beam_result_bytes<A>()) +
         adjacency_bytes_per_particle(adj, m.particles.size());
}

/// Bytes the beam pass alone streams per particle: the beams (and their results when stored),
/// the adjacency, each particle's position and orientation read once (the beams' ends reuse
/// them from cache thanks to the Morton order) and, for the fused pass, its force and torque
/// written.
template <class A>
double beam_pass_bytes_per_particle(const Model& m, const A& adj) {
  const double n = static_cast<double>(m.particles.size());
  const double beams = static_cast<double>(m.beams.size());
  const ParticleStore& p = m.particles;
  const double sums = FusedBeamPass<A> ? 3 * elem(p.fx) + 3 * elem(p.tx) : 0.0;
  return beams / n * static_cast<double>(BeamStore::bytes_per_beam() + step_beam_result_bytes<A>()) +
         (FusedBeamPass<A> ? adjacency_bytes_per_particle(adj, m.particles.size()) : 0.0) +
         3 * elem(p.px) + 4 * elem(p.qw) + sums;
}

/// One beam pass with fracture on, through whichever pass the kernel has.
template <class A>
BeamPassStats run_beam_pass(Model& m, const A& adj, BeamResults& scratch) {
  if constexpr (FusedBeamPass<A>) {
    return beam_pass(m, adj, true, 0.0);
  } else {
    if (scratch.fx.size() != m.beams.size()) scratch.resize(m.beams.size());
    return compute_beam_pass(m, scratch, true);
  }
}

/// FCC block of `cells`³ cubic cells (4 particles each: 29 → 1e5, 63 → 1e6), d = 0.1 mm,
/// 10 % weak beams as in the scenes.
inline Model intact_fcc(int cells) {
  Material mat = verify::reference_material();
  mat.weak_fraction = 0.1;
  return verify::fcc_block(cells, cells, cells, 1e-4, mat);
}

/// The same block with `fraction` of its beams broken at random (fixed seed) and compacted away,
/// as after the kernel's periodic compaction; the ends are tagged as contact candidates. Then
/// the block is squeezed uniformly by `squeeze_strain`, so freed neighbours overlap and their
/// contacts carry force from the first step (the squeeze is below the fracture strain).
inline Model broken_fcc(int cells, double fraction = 0.3, double squeeze_strain = 1e-4,
                        std::uint64_t seed = 2026) {
  Model m = intact_fcc(cells);
  std::mt19937_64 rng(seed);
  verify::break_beams_at_random(m, fraction, rng);
  verify::squeeze_about_centre(m, squeeze_strain);
  return m;
}

/// dt = safety × dt_crit (Lanczos on the intact beams, with the contact bound).
inline double safe_dt_s(const Model& m, double safety = 0.5) {
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  double d_min = 0;
  for (double r : m.particles.radius) d_min = (d_min == 0 || 2 * r < d_min) ? 2 * r : d_min;
  const ContactParameters cp = ContactParameters::from(m.material, d_min);
  return safety * stable_timestep(m, adj, cp.stiffness_N_m, cp.damping_ratio, {}, 30).dt_crit_s;
}

/// main() for the benchmark executables: measures the triad for 1 thread and for the maximum
/// thread count before any case runs, and prints both in the report's context block.
/// `min_time_s` > 0 is the default minimum time per case, which --benchmark_min_time overrides
/// (a case's own MinTime would override the flag instead).
inline int run_main(int argc, char** argv, double min_time_s = 0) {
  const int max_threads = omp_get_max_threads();
  std::vector<char*> args(argv, argv + argc);
  std::string min_time_flag = "--benchmark_min_time=" + std::to_string(min_time_s);
  const bool flag_given = std::any_of(args.begin(), args.end(), [](const char* a) {
    return std::string(a).rfind("--benchmark_min_time", 0) == 0;
  });
  if (min_time_s > 0 && !flag_given) args.insert(args.begin() + 1, min_time_flag.data());
  argc = static_cast<int>(args.size());
  args.push_back(nullptr);
  argv = args.data();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  for (int t : {1, max_threads}) {
    benchmark::AddCustomContext("triad_GB_s_" + std::to_string(t) + "_threads",
                                std::to_string(triad_GB_s(t)));
    if (max_threads == 1) break;
  }
  omp_set_num_threads(max_threads);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace brisance::bench

// One full time step (kick, drift, beam pass with fracture test, gather, contacts, kick) on an
// intact FCC lattice and on the same lattice with 30 % of its beams broken, where nearly every
// particle is a contact candidate and the freed pairs overlap. Reports particle-steps/s, the
// bytes each particle-step streams (counted from the data layout) and achieved / triad bandwidth.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <map>
#include <utility>

#include "bench/bench_support.h"
#include "engine/kernel/simulation.h"

namespace {

using namespace brisance;

/// A lattice and its time step, built once per process: Google Benchmark calls a case several
/// times while it settles the iteration count, and a 10⁶ lattice with its Lanczos bound takes
/// longer to build than the steps it times.
struct Lattice {
  Model model;
  double dt_s;
};
const Lattice& lattice(int cells, bool broken) {
  static std::map<std::pair<int, bool>, Lattice> built;
  auto it = built.find({cells, broken});
  if (it == built.end()) {
    Model m = broken ? bench::broken_fcc(cells) : bench::intact_fcc(cells);
    const double dt_s = bench::safe_dt_s(m);
    it = built.emplace(std::pair{cells, broken}, Lattice{std::move(m), dt_s}).first;
  }
  return it->second;
}

void run_steps(benchmark::State& state, const Lattice& lattice, int threads) {
  omp_set_num_threads(threads);
  Model m = lattice.model;  // stepped below; the cached one stays as built
  Simulation sim(m, {.dt_s = lattice.dt_s});
  sim.start();
  for (int s = 0; s < 5; ++s) sim.step();  // contact lists built, first breaks done
  const std::uint64_t broken0 = sim.broken_beams();
  for (auto _ : state) sim.step();
  bench::report_throughput(state, static_cast<double>(m.particles.size()),
                           bench::step_bytes_per_particle(m, sim.adjacency()), threads);
  state.counters["beams_per_particle"] =
      static_cast<double>(m.beams.count_intact()) / static_cast<double>(m.particles.size());
  state.counters["contact_candidates"] = static_cast<double>(sim.contacts().candidates());
  state.counters["broken_in_run"] = static_cast<double>(sim.broken_beams() - broken0);
  state.counters["contact_rebuilds"] = static_cast<double>(sim.contacts().rebuilds());
}

void BM_StepIntactFcc(benchmark::State& state) {
  run_steps(state, lattice(static_cast<int>(state.range(0)), false),
            static_cast<int>(state.range(1)));
}

void BM_StepBroken30Fcc(benchmark::State& state) {
  run_steps(state, lattice(static_cast<int>(state.range(0)), true),
            static_cast<int>(state.range(1)));
}

// 29³ cells ≈ 1e5 particles, 63³ ≈ 1e6; 1 and 2 threads. Each case runs for at least 2 s unless
// --benchmark_min_time says otherwise (run_main).
BENCHMARK(BM_StepIntactFcc)
    ->Args({29, 1})->Args({29, 2})->Args({63, 1})->Args({63, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_StepBroken30Fcc)
    ->Args({29, 1})->Args({29, 2})->Args({63, 1})->Args({63, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) { return brisance::bench::run_main(argc, argv, 2.0); }

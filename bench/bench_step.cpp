// One full time step (kick, drift, beam pass with fracture test, gather, contacts, kick) on an
// intact FCC lattice and on the same lattice with 30 % of its beams broken, where nearly every
// particle is a contact candidate and the freed pairs overlap. Reports particle-steps/s, the
// bytes each particle-step streams (counted from the data layout) and achieved / triad bandwidth.
#include <benchmark/benchmark.h>
#include <omp.h>

#include "bench/bench_support.h"
#include "engine/kernel/simulation.h"

namespace {

using namespace brisance;

void run_steps(benchmark::State& state, Model m, int threads) {
  omp_set_num_threads(threads);
  Simulation sim(m, {.dt_s = bench::safe_dt_s(m)});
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
  run_steps(state, bench::intact_fcc(static_cast<int>(state.range(0))),
            static_cast<int>(state.range(1)));
}

void BM_StepBroken30Fcc(benchmark::State& state) {
  run_steps(state, bench::broken_fcc(static_cast<int>(state.range(0))),
            static_cast<int>(state.range(1)));
}

// 29³ cells ≈ 1e5 particles, 63³ ≈ 1e6; 1 and 2 threads.
BENCHMARK(BM_StepIntactFcc)
    ->Args({29, 1})->Args({29, 2})->Args({63, 1})->Args({63, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_StepBroken30Fcc)
    ->Args({29, 1})->Args({29, 2})->Args({63, 1})->Args({63, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace

int main(int argc, char** argv) { return brisance::bench::run_main(argc, argv); }

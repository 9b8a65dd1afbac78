// One full time step (kick, drift, beam pass with fracture test, gather, contact search on the
// free surface, kick) on an intact FCC lattice. Reports particle-steps/s and the bytes each
// particle owns in the step's working set, counted from the data layout.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>

#include "engine/kernel/simulation.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/verify/test_models.h"

namespace {

using namespace brisance;

void BM_StepIntactFcc(benchmark::State& state) {
  const int cells = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  omp_set_num_threads(threads);
  Material mat = verify::reference_material();
  mat.weak_fraction = 0.1;
  Model m = verify::fcc_block(cells, cells, cells, 1e-4, mat);
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  const double dt = 0.5 * stable_timestep(m, adj, 0.0, 30).dt_crit_s;
  Simulation sim(m, {.dt_s = dt});
  sim.start();
  for (auto _ : state) sim.step();
  const double n = static_cast<double>(m.particles.size());
  const double beams = static_cast<double>(m.beams.size());
  state.counters["particles"] = n;
  state.counters["threads"] = threads;
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(n * state.iterations(), benchmark::Counter::kIsRate);
  // Working set per particle: particle arrays, its share of beams with their per-step results,
  // and the particle→beam adjacency (4-byte beam id + 1-byte end flag per entry, two per beam).
  const double bytes = ParticleStore::bytes_per_particle() +
                       beams / n * (BeamStore::bytes_per_beam() + BeamResults::bytes_per_beam() + 10) +
                       4;
  state.counters["bytes_per_particle"] = bytes;
  state.counters["beams_per_particle"] = beams / n;
}

// 29³ cells ≈ 1e5 particles, 63³ ≈ 1e6; 1 and 2 threads.
BENCHMARK(BM_StepIntactFcc)
    ->Args({29, 1})->Args({29, 2})->Args({63, 1})->Args({63, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();

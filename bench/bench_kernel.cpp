// The kernel's passes alone: the beam pass (deformation, fracture test, loads of every intact
// beam), the cell-grid build and the full rebuild of the contact search, and fragment labelling
// (union-find over the intact beams). Each reports particles/s (a "particle-step" is one pass over one particle),
// the bytes one particle's share of the pass streams, and achieved / triad bandwidth.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <numeric>

#include "bench/bench_support.h"
#include "engine/analysis/fit_api.h"
#include "engine/kernel/contact_grid.h"
#include "engine/kernel/contacts.h"

namespace {

using namespace brisance;

void BM_BeamForces(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(1));
  Model m = bench::intact_fcc(static_cast<int>(state.range(0)));
  omp_set_num_threads(threads);
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  BeamResults scratch;  // used only by a kernel that stores per-beam results
  for (auto _ : state) {
    BeamPassStats s = bench::run_beam_pass(m, adj, scratch);
    benchmark::DoNotOptimize(s);
    benchmark::ClobberMemory();
  }
  bench::report_throughput(state, static_cast<double>(m.particles.size()),
                           bench::beam_pass_bytes_per_particle(m, adj), threads);
  state.counters["fused_pass"] = bench::FusedBeamPass<Adjacency> ? 1 : 0;
  state.counters["beams_per_s"] = benchmark::Counter(
      static_cast<double>(m.beams.size()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}

// The contact search's cell grid (ContactGrid, as the kernel builds it): cell indices in parallel
// blocks, the counting sort serially, then the cell-ordered copies of positions and radii, over
// all particles (in the 30 % broken lattice almost every particle is a candidate). Cell side
// 1.2 d = diameter + skin; 1 and 2 threads.
void BM_ContactGridBuild(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(1));
  Model m = bench::broken_fcc(static_cast<int>(state.range(0)));
  omp_set_num_threads(threads);
  const ParticleStore& p = m.particles;
  std::vector<std::uint32_t> members(p.size());
  std::iota(members.begin(), members.end(), 0u);
  const verify::Bounds box = verify::centre_bounds(p);
  const double lo[3] = {box.lo.x, box.lo.y, box.lo.z}, hi[3] = {box.hi.x, box.hi.y, box.hi.z};
  const double cell_m = 1.2 * 2 * p.radius[0];
  ContactGrid grid;
  for (auto _ : state) {
    grid.build(p, members, lo, hi, cell_m);
    benchmark::ClobberMemory();
  }
  // Per member: its position, radius and id read, its cell, slot, id and four copies written;
  // plus the cell offsets.
  const double n = static_cast<double>(p.size());
  const double bytes = 8 * bench::elem(p.px) + 4 * bench::elem(members) +
                       static_cast<double>(grid.cell_count() + 1) * bench::elem(members) / n;
  bench::report_throughput(state, n, bytes, threads, "particles_per_s");
  state.counters["cells"] = static_cast<double>(grid.cell_count());
}

// What a fracturing run pays whenever a particle becomes a contact candidate (the quickstart:
// on a third of its steps) and the steady step never shows: a fresh Contacts per iteration, so
// each add_forces collects the candidates, builds the cell grid, searches the neighbours, finds
// the joining beams and then evaluates the pair forces once. Broken lattice, 1 and 2 threads.
// Bytes: a floor (each candidate's position and id read once); the search reads more.
void BM_ContactRebuild(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(1));
  Model m = bench::broken_fcc(static_cast<int>(state.range(0)));
  omp_set_num_threads(threads);
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  const double d_m = 2 * m.particles.radius[0];
  const ContactParameters params = ContactParameters::from(m.material, d_m);
  std::size_t candidates = 0;
  for (auto _ : state) {
    Contacts contacts(params, 0.2 * d_m);
    benchmark::DoNotOptimize(contacts.add_forces(m, adj, true));
    candidates = contacts.candidates();
    benchmark::ClobberMemory();
  }
  bench::report_throughput(state, static_cast<double>(m.particles.size()),
                           3 * bench::elem(m.particles.px) + sizeof(std::uint32_t), threads,
                           "particles_per_s");
  state.counters["contact_candidates"] = static_cast<double>(candidates);
}

void BM_LabelFragments(benchmark::State& state) {
  // With the broken beams kept in place, flagged broken, as the labelling sees them at the end.
  Model m = bench::intact_fcc(static_cast<int>(state.range(0)));
  if (state.range(1)) {
    std::mt19937_64 rng(2026);
    std::bernoulli_distribution broken(0.3);
    for (auto& f : m.beams.intact) f = broken(rng) ? 0 : 1;
  }
  const BeamStore& b = m.beams;
  const std::size_t n = m.particles.size();
  std::size_t fragments = 0;
  for (auto _ : state) {
    analysis::FragmentLabels l =
        analysis::label_fragments(n, b.i.data(), b.j.data(), b.intact.data(), b.size());
    fragments = l.size.size();
    benchmark::DoNotOptimize(l.fragment_of.data());
  }
  // Per beam: both ends and the intact flag read; per particle: its label written.
  const double bytes = static_cast<double>(b.size()) / static_cast<double>(n) *
                           (bench::elem(b.i) + bench::elem(b.j) + bench::elem(b.intact)) +
                       sizeof(std::uint32_t);
  bench::report_throughput(state, static_cast<double>(n), bytes, 1, "particles_per_s");
  state.counters["fragments"] = static_cast<double>(fragments);
}

BENCHMARK(BM_BeamForces)
    ->Args({29, 1})->Args({29, 2})->Args({63, 1})->Args({63, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(BM_ContactGridBuild)
    ->Args({29, 1})->Args({29, 2})->Args({63, 1})->Args({63, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ContactRebuild)
    ->Args({29, 1})->Args({29, 2})->Args({63, 1})->Args({63, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime();
// Second argument: 0 intact (one fragment), 1 with 30 % of the beams broken.
BENCHMARK(BM_LabelFragments)
    ->Args({29, 0})->Args({29, 1})->Args({63, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) { return brisance::bench::run_main(argc, argv); }

// STREAM-like triad a[i] = b[i] + s·c[i] over arrays far larger than the caches (3 × 512 MiB;
// the VM reports a 480 MiB L3): the memory bandwidth the kernel's bytes per particle-step are
// compared against (DESIGN §6). The other benchmarks run the same probe (bench_support.h) and
// print it in their context block, so each report carries its own limit.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <vector>

#include "bench/bench_support.h"

namespace {

void BM_Triad(benchmark::State& state) {
  const std::size_t n = brisance::bench::kTriadLength;
  const int threads = static_cast<int>(state.range(0));
  omp_set_num_threads(threads);
  std::vector<double> a(n), b(n), c(n);
  const double s = 3.0;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {  // first touch by the threads that use the pages
    a[i] = 0.0;
    b[i] = 1.0;
    c[i] = 2.0;
  }
  for (auto _ : state) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.counters["threads"] = threads;
  // Read b and c, write a (the write-allocate read is not counted, as in STREAM).
  state.counters["bandwidth_GB_s"] = benchmark::Counter(
      3.0 * sizeof(double) * n * state.iterations() / 1e9, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Triad)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

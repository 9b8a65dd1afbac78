// STREAM-like triad a[i] = b[i] + s·c[i] over arrays far larger than the caches: the memory
// bandwidth the kernel's bytes per particle-step are compared against (DESIGN §6).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <vector>

namespace {

void BM_Triad(benchmark::State& state) {
  const std::size_t n = std::size_t{1} << 24;  // 3 × 128 MiB
  const int threads = static_cast<int>(state.range(0));
  omp_set_num_threads(threads);
  std::vector<double> a(n), b(n, 1.0), c(n, 2.0);
  const double s = 3.0;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) a[i] = 0.0;  // first touch by the threads that use it
  for (auto _ : state) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.counters["threads"] = threads;
  // Read b and c, write a (counting the write-allocate read as STREAM does not).
  state.counters["bandwidth_GB_s"] = benchmark::Counter(
      3.0 * sizeof(double) * n * state.iterations() / 1e9, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Triad)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

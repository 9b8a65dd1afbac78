// Fragment analysis speed: histogram and full analysis (regions, law fits with model selection,
// Swebrec) of 10⁶ fragments sampled from Eq. 3.2 (α = 5/3, s_f = 10, s_i = 10³, s_b = 10⁵).
// Items = fragments. Issue 4 asks for < 1 s per 10⁶ fragments on one core. Bytes per item:
// the fragment's size and volume read once (the analysis's input arrays).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "bench/bench_support.h"
#include "engine/analysis/fit_api.h"
#include "engine/analysis/size_distribution.h"

namespace {

struct Sample {
  std::vector<std::uint64_t> sizes;
  std::vector<double> volume_m3;
};

const Sample& sample() {
  static const Sample s = [] {
    Sample out;
    std::mt19937_64 rng(42);
    const double C1 = 5.8e5, C2 = 5.8e4, C3 = 5.8e-2, a = 5.0 / 3, sf = 10, si = 1e3, sb = 1e5;
    auto n = [&](double x) {
      return C1 * std::pow(x, -a) * std::exp(-x / sf) + C2 * std::pow(x, -a) * std::exp(-x / si) +
             C3 * std::exp(-x / sb);
    };
    for (std::uint64_t k = 1; k <= 40000; ++k) {
      std::poisson_distribution<std::uint64_t> p(n(static_cast<double>(k)));
      for (std::uint64_t c = p(rng); c > 0; --c) out.sizes.push_back(k);
    }
    std::exponential_distribution<double> ex(1 / sb);
    std::poisson_distribution<std::uint64_t> nb(C3 * sb * std::exp(-40000 / sb));
    for (std::uint64_t c = nb(rng); c > 0; --c)
      out.sizes.push_back(40001 + static_cast<std::uint64_t>(ex(rng)));
    for (auto s : out.sizes) out.volume_m3.push_back(s * 5.24e-13);
    return out;
  }();
  return s;
}

void BM_Histogram(benchmark::State& state) {
  const auto& s = sample();
  for (auto _ : state) {
    auto d = brisance::analysis::fragments_to_ns(s.sizes, 0.1);
    benchmark::DoNotOptimize(d.points.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.sizes.size()));
  brisance::bench::report_throughput(state, static_cast<double>(s.sizes.size()),
                                     brisance::bench::elem(s.sizes), 1, "fragments_per_s");
}

void BM_AnalyzeFragments(benchmark::State& state) {
  const auto& s = sample();
  brisance::analysis::FitOptions o;
  for (auto _ : state) {
    auto j = brisance::analysis::analyze_fragments(s.sizes, s.volume_m3, o);
    benchmark::DoNotOptimize(j);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.sizes.size()));
  brisance::bench::report_throughput(
      state, static_cast<double>(s.sizes.size()),
      brisance::bench::elem(s.sizes) + brisance::bench::elem(s.volume_m3), 1, "fragments_per_s");
  state.counters["fragments"] = static_cast<double>(s.sizes.size());
}

}  // namespace

BENCHMARK(BM_Histogram)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyzeFragments)->Unit(benchmark::kMillisecond);
int main(int argc, char** argv) { return brisance::bench::run_main(argc, argv); }

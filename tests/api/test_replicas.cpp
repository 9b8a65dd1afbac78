// "replicas": N runs N packings with seeds seed … seed+N−1 and sums their fragment size
// distributions (Paper IV: five packings). Checked against the same seeds run one at a time.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "engine/api/run_job.h"

namespace brisance {
namespace {

using json = nlohmann::json;

/// A random packing (so each seed is a different packing, not only other weak beams) in a
/// 0.8 mm cube of 0.1 mm particles, torn apart by an expansion: a few hundred particles,
/// dozens of fragments, well under a second.
json tiny_job(std::uint64_t seed, int replicas) {
  return {{"name", "replicas"},
          {"seed", seed},
          {"replicas", replicas},
          {"scene",
           {{"kind", "box"}, {"size_mm", {0.8, 0.8, 0.8}}, {"particle_diameter_mm", 0.1},
            {"packing", "random"}}},
          {"load", {{"kind", "expansion"}, {"strain_rate_per_s", 10000}}},
          {"run", {{"t_end_us", 3}}},
          {"analysis", {{"fit", "none"}}}};
}

/// n(s) for s <= 10, where the histogram counts exactly (bins of one integer; above, log bins
/// hold counts per integer, engine/analysis/size_distribution.h).
std::map<std::uint64_t, double> exact_n_s(const json& result) {
  std::map<std::uint64_t, double> out;
  for (const auto& row : result["fragments"]["n_s"])
    if (row[0].get<double>() <= 10) out[std::llround(row[0].get<double>())] += row[1].get<double>();
  return out;
}

std::uint64_t binned_count(const json& result) {
  std::uint64_t c = 0;
  for (const auto& b : result["n_s_bins"]) c += b.value("count", std::uint64_t{0});
  return c;
}

TEST(Replicas, ThreePackingsSumTheirFragments) {
  const std::uint64_t seed = 7;
  const json combined = run_job(tiny_job(seed, 3));
  ASSERT_EQ(combined["status"], "succeeded");
  ASSERT_EQ(combined["replicas"].size(), 3u);

  std::uint64_t count_sum = 0;
  std::map<std::uint64_t, double> n_s_sum;
  std::set<std::uint64_t> particle_counts;
  for (int k = 0; k < 3; ++k) {
    const json& rep = combined["replicas"][k];
    EXPECT_EQ(rep["seed"].get<std::uint64_t>(), seed + k);
    EXPECT_EQ(rep["status"], "completed");
    const json single = run_job(tiny_job(seed + k, 1));
    ASSERT_EQ(single["status"], "succeeded");
    // The replica is the single-seed run: same packing, same steps, same breakage.
    EXPECT_EQ(rep["particles"], single["replicas"][0]["particles"]);
    EXPECT_EQ(rep["steps"], single["replicas"][0]["steps"]);
    EXPECT_EQ(rep["broken_beams"], single["replicas"][0]["broken_beams"]);
    particle_counts.insert(rep["particles"].get<std::uint64_t>());
    const std::uint64_t c = single["fragments"]["count"].get<std::uint64_t>();
    EXPECT_GT(c, 1u) << "seed " << seed + k << " did not fragment: the test would prove nothing";
    count_sum += c;
    for (const auto& [s, n] : exact_n_s(single)) n_s_sum[s] += n;
  }
  EXPECT_GT(particle_counts.size(), 1u) << "the seeds should give different packings";
  EXPECT_EQ(combined["fragments"]["count"].get<std::uint64_t>(), count_sum);
  // n(s) of the sum is the sum of the n(s) where n(s) is an exact count, and the histogram
  // holds every fragment of the three packings.
  EXPECT_EQ(exact_n_s(combined), n_s_sum);
  EXPECT_EQ(binned_count(combined), count_sum);
  std::printf("[replicas] seeds %llu..%llu: %llu fragments = sum of the three single runs\n",
              static_cast<unsigned long long>(seed), static_cast<unsigned long long>(seed + 2),
              static_cast<unsigned long long>(count_sum));
}

TEST(Replicas, Deterministic) {
  const json a = run_job(tiny_job(3, 3));
  const json b = run_job(tiny_job(3, 3));
  EXPECT_EQ(a["state_hash"], b["state_hash"]);
  EXPECT_EQ(a["fragments"]["n_s"], b["fragments"]["n_s"]);
  // The combined hash depends on every replica, not only the last.
  const json c = run_job(tiny_job(4, 3));
  EXPECT_NE(a["state_hash"], c["state_hash"]);
}

}  // namespace
}  // namespace brisance

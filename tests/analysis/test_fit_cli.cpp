// `brisance fit` through the library entry (engine/apps/cmd_fit.cpp only forwards to it).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/analysis/fit_cli.h"
#include "tests/analysis/fixtures.h"

namespace brisance::analysis {
namespace {

struct Run {
  int code;
  std::string out, err;
};
Run run(std::vector<std::string> args) {
  std::ostringstream o, e;
  const int c = run_fit_command(args, o, e);
  return {c, o.str(), e.str()};
}

const std::string kE1 = testing::fixture_dir() + "/E1_12gm.csv";

TEST(FitCli, HelpExitsZero) {
  const auto r = run({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--kind sieve|fragments"), std::string::npos);
  EXPECT_NE(r.out.find("prediction interval"), std::string::npos);  // the search is documented
  EXPECT_NE(r.out.find("Table E"), std::string::npos);
  EXPECT_NE(r.out.find("--drop-row"), std::string::npos);
}

TEST(FitCli, TableByDefault) {
  const auto r = run({kE1, "--kind", "sieve", "--fine", "0:1", "--inter", "1:20"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("fine"), std::string::npos);
  EXPECT_NE(r.out.find("-1.643"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("intercept (offset)"), std::string::npos);
}

TEST(FitCli, JsonCarriesFitAndRegions) {
  const auto r = run({kE1, "--kind", "sieve", "--json", "--fine", "0:1", "--inter", "1:20"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["regions"]["fine"]["slope"].get<double>(), -1.6425, 0.002);
  EXPECT_EQ(j["regions"]["intermediate"]["n_points"], 12);
  EXPECT_TRUE(j["fit"].contains("selected"));
}

TEST(FitCli, OneWindowFixedTheOtherSearched) {
  auto r = run({kE1, "--kind", "sieve", "--json", "--law", "none", "--fine", "0:1"});
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out)["regions"];
  EXPECT_EQ(j["method"], "given_fine");
  EXPECT_EQ(j["fine"]["n_points"], 5);
  EXPECT_EQ(j["intermediate"]["window_mm"][0], 1.0);
  EXPECT_EQ(j["comparison"]["status"], "ok");
  r = run({kE1, "--kind", "sieve", "--json", "--law", "none", "--inter", "1:20"});
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out)["regions"];
  EXPECT_EQ(j["method"], "given_intermediate");
  EXPECT_EQ(j["fine"]["window_mm"], nlohmann::json::parse("[0.0, 1.0]"));
  EXPECT_FALSE(j["auto"]["fine_start"].get<std::string>().empty());
}

TEST(FitCli, RegionsOneAndThree) {
  auto r = run({kE1, "--kind", "sieve", "--json", "--law", "none", "--regions", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out)["regions"];
  EXPECT_EQ(j["fine"]["status"], "ok");
  EXPECT_EQ(j["intermediate"]["status"], "skipped");
  EXPECT_EQ(j["auto"]["detector"], "longest_straight_range");
  r = run({kE1, "--kind", "sieve", "--json", "--law", "none", "--regions", "3"});
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out)["regions"];
  ASSERT_TRUE(j.contains("boulders"));
  EXPECT_EQ(j["boulders"]["status"], "ok") << j["boulders"].dump();
  EXPECT_GE(j["boulders"]["window_mm"][0].get<double>(),
            j["intermediate"]["window_mm"][1].get<double>() * (1 - 1e-12));
  for (const char* bad : {"0", "4", "two"}) {
    r = run({kE1, "--kind", "sieve", "--regions", bad});
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_NE(r.err.find("--regions"), std::string::npos) << r.err;
  }
}

TEST(FitCli, DropRowIsEchoedInTheTable) {
  const auto r = run({kE1, "--kind", "sieve", "--law", "none", "--drop-row", "18"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("dropped rows: 18 mm (row 17)"), std::string::npos) << r.out;
  EXPECT_EQ(run({kE1, "--kind", "sieve", "--drop-row", "17"}).code, 2);
}

TEST(FitCli, BadInputExitsTwoNamingTheRow) {
  const std::string path = ::testing::TempDir() + "bad_sieve.csv";
  std::ofstream(path) << "mesh_mm,mpf_percent\n0.1,5\n0.2,150\n";
  const auto r = run({path, "--kind", "sieve"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("row 3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("mpf_percent"), std::string::npos) << r.err;
  std::remove(path.c_str());
}

TEST(FitCli, BadOptionsExitTwo) {
  EXPECT_EQ(run({kE1}).code, 2);                                        // --kind missing
  EXPECT_EQ(run({kE1, "--kind", "sand"}).code, 2);
  EXPECT_EQ(run({kE1, "--kind", "sieve", "--fine", "1"}).code, 2);      // no LO:HI
  EXPECT_EQ(run({kE1, "--kind", "sieve", "--regions", "1", "--inter", "1:20"}).code, 2);
  EXPECT_EQ(run({kE1, "--kind", "sieve", "--table-e", "2:1"}).code, 2);
  EXPECT_EQ(run({kE1, "--kind", "sieve", "--x-min", "abc"}).code, 2);
  EXPECT_EQ(run({kE1, "--kind", "sieve", "--bogus"}).code, 2);
  EXPECT_EQ(run({"/nonexistent.csv", "--kind", "sieve"}).code, 2);
  EXPECT_EQ(run({kE1, "--kind", "sieve", "--law", "eq4"}).code, 2);
}

TEST(FitCli, XMinOverride) {
  const auto r = run({testing::fixture_dir() + "/E5_0.22kgm3.csv", "--kind", "sieve", "--json",
                      "--x-min", "0.005", "--fine", "0:0.5", "--inter", "0.5:203.2", "--law", "none"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["regions"]["fine"]["slope"].get<double>(), -1.6403, 0.002);
  EXPECT_EQ(j["regions"]["fine"]["n_points"], 7);
}

TEST(FitCli, FragmentsKindAndPlot) {
  const std::string path = ::testing::TempDir() + "frag.csv";
  {
    std::ofstream f(path);
    f << "particles,volume_m3\n";
    // A small power-law-ish list: s repeated ~ 2000 s^-5/3 times.
    for (int s = 1; s <= 300; ++s)
      for (int k = 0; k < static_cast<int>(2000 * std::pow(s, -5.0 / 3)); ++k)
        f << s << "," << s * 1e-12 << "\n";
  }
  const std::string svg = ::testing::TempDir() + "frag.svg";
  const auto r = run({path, "--kind", "fragments", "--json", "--plot", svg});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["fragments"]["count"].get<int>(), 2000);
  const std::string s = testing::read_file(svg);
  EXPECT_NE(s.find("<svg"), std::string::npos);
  EXPECT_NE(s.find("<circle"), std::string::npos);
  EXPECT_NE(s.find("<polyline"), std::string::npos);
  std::ofstream(path) << "particles,volume_m3\n3,1e-12\n0,1e-12\n";
  const auto bad = run({path, "--kind", "fragments"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("row 3"), std::string::npos) << bad.err;
  std::remove(path.c_str());
  std::remove(svg.c_str());
}

// The plot path is a file name and nothing else: no shell sees it, so quotes, blanks and
// "$(...)" neither break the conversion nor run anything.
TEST(FitCli, PlotPathWithQuoteSpaceAndCommandSubstitution) {
  namespace fs = std::filesystem;
  std::string templ = (fs::temp_directory_path() / "brisance-plot-XXXXXX").string();
  const fs::path dir = ::mkdtemp(templ.data());
  // A shell would run these in the working directory (a file name cannot hold a '/').
  const std::string marker = "brisance-pwned-" + dir.filename().string();
  for (const char* ext : {".png", ".svg"}) {
    const fs::path plot = dir / (std::string("it's a $(touch ") + marker + ") `touch " + marker + "` plot" + ext);
    const auto r = run({kE1, "--kind", "sieve", "--plot", plot.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_TRUE(fs::exists(plot)) << plot;
    const std::string head = testing::read_file(plot.string()).substr(0, 8);
    if (std::string(ext) == ".png") EXPECT_EQ(head.substr(1, 3), "PNG");
    else EXPECT_EQ(head.substr(0, 5), "<?xml");
    EXPECT_FALSE(fs::exists(fs::current_path() / marker)) << "a shell ran the file name";
    EXPECT_FALSE(fs::exists(plot.string() + ".svg")) << "the intermediate SVG stays behind";
  }
  const auto bad = run({kE1, "--kind", "sieve", "--plot", (dir / "plot.gif").string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("ends in .svg or .png"), std::string::npos) << bad.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace brisance::analysis

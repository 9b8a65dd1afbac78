// What surrounds a run, through the real binary: pack and packing_file, sweep (grid, summary,
// resume, shared packing), plot, the per-fragment CSV, the result's echo and warnings. The
// binary is started with an argument vector (no shell), so odd file names reach it as they are.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/job_schema.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// CSV rows as cells (no quoted commas in what these tests read).
std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream l(line);
    for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << "no column " << name;
  return static_cast<std::size_t>(it - header.begin());
}

class OutputsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string templ = (fs::temp_directory_path() / "brisance-outputs-XXXXXX").string();
    dir_ = ::mkdtemp(templ.data());
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  /// `brisance ARGS...` in the test directory, one thread.
  Outcome brisance(const std::vector<std::string>& args) {
    const fs::path out = dir_ / ".stdout", err = dir_ / ".stderr";
    std::vector<std::string> all = {BRISANCE_BINARY};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_text = {"OMP_NUM_THREADS=1", "OMP_WAIT_POLICY=passive"};
    for (char** e = environ; *e; ++e)
      if (std::string(*e).rfind("OMP_", 0) != 0) env_text.emplace_back(*e);
    std::vector<char*> env;
    for (auto& e : env_text) env.push_back(e.data());
    env.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const fs::path here = fs::current_path();
    fs::current_path(dir_);
    pid_t pid = 0;
    const int started = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), env.data());
    fs::current_path(here);
    posix_spawn_file_actions_destroy(&actions);
    Outcome o;
    if (started != 0) return o;
    int status = 0;
    waitpid(pid, &status, 0);
    o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.out = read_text(out);
    o.err = read_text(err);
    return o;
  }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

  json result(const fs::path& run_dir) { return json::parse(read_text(run_dir / "result.json")); }

  fs::path dir_;
};

/// A random-packed box torn by an expansion (a few hundred particles, about a second).
constexpr const char* kJob = R"({
  "name": "outputs",
  "seed": 5,
  "scene": { "kind": "box", "size_mm": [0.8, 0.8, 0.8], "particle_diameter_mm": 0.1, "packing": "random" },
  "load": { "kind": "expansion", "strain_rate_per_s": 10000 },
  "run": { "t_end_us": 3, "history_every_us": 0.5 },
  "analysis": { "fit": "auto" }
})";

TEST_F(OutputsCli, PackThenRunFromThePackingGivesTheSameBits) {
  write("job.json", kJob);
  const Outcome packed = brisance({"pack", "job.json", "--out", "box.bpk"});
  ASSERT_EQ(packed.exit_code, 0) << packed.err;
  EXPECT_TRUE(has(packed.out, "particles")) << packed.out;
  ASSERT_EQ(brisance({"run", "job.json", "--out", "in_place", "-q"}).exit_code, 0);
  // A relative path names the file from the working directory; the result echoes it absolute.
  const Outcome from_file = brisance({"run", "job.json", "--out", "from_file", "-q", "--set", "scene.packing_file=box.bpk"});
  ASSERT_EQ(from_file.exit_code, 0) << from_file.err;
  const json a = result(dir_ / "in_place"), b = result(dir_ / "from_file");
  EXPECT_EQ(a["state_hash"], b["state_hash"]);
  EXPECT_EQ(a["fragments"]["count"], b["fragments"]["count"]);
  EXPECT_EQ(fs::path(b["job"]["scene"]["packing_file"].get<std::string>()), fs::canonical(dir_ / "box.bpk"));

  EXPECT_EQ(brisance({"pack", "--help"}).exit_code, 0);
  const Outcome no_out = brisance({"pack", "job.json"});
  EXPECT_EQ(no_out.exit_code, 2);
  EXPECT_TRUE(has(no_out.err, "--out")) << no_out.err;
}

TEST_F(OutputsCli, RunWritesTheFragmentTable) {
  write("job.json", kJob);
  ASSERT_EQ(brisance({"run", "job.json", "--out", "run", "-q"}).exit_code, 0);
  const json r = result(dir_ / "run");
  EXPECT_EQ(r["fragments"]["table_csv"], "fragments.csv");
  const auto rows = csv_rows(read_text(dir_ / "run" / "fragments.csv"));
  ASSERT_GE(rows.size(), 2u);
  const auto& h = rows[0];
  EXPECT_EQ(h, (std::vector<std::string>{"replica", "fragment", "size_particles", "mass_kg", "equivalent_diameter_mm",
                                         "centroid_x_mm", "centroid_y_mm", "centroid_z_mm", "velocity_x_m_s",
                                         "velocity_y_m_s", "velocity_z_m_s", "speed_m_s"}));
  EXPECT_EQ(rows.size() - 1, r["fragments"]["count"].get<std::size_t>());
  double particles = 0, mass = 0;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    particles += std::stod(rows[k][column(h, "size_particles")]);
    mass += std::stod(rows[k][column(h, "mass_kg")]);
    const double x = std::stod(rows[k][column(h, "centroid_x_mm")]);
    EXPECT_TRUE(x > -1 && x < 2) << "centroid in mm near the 0.8 mm box, got " << x;
  }
  EXPECT_EQ(particles, r["scene"]["particles"].get<double>());
  // Mass = density × the particles' volume (2400 kg/m³ by default).
  const double d = 1e-4, volume = r["scene"]["particles"].get<double>() * M_PI * d * d * d / 6;
  EXPECT_NEAR(mass, 2400 * volume, 1e-9 * mass);
}

TEST_F(OutputsCli, ResultEchoesOnlyTheFieldsThatApply) {
  write("job.json", kJob);
  ASSERT_EQ(brisance({"run", "job.json", "--out", "run", "-q"}).exit_code, 0);
  const json r = result(dir_ / "run");
  const json& job = r["job"];
  EXPECT_FALSE(job["scene"].contains("diameter_mm"));  // a box has edges, not a diameter
  EXPECT_FALSE(job["scene"].contains("crack"));
  EXPECT_FALSE(job["scene"].contains("packing_format"));
  EXPECT_FALSE(job["load"].contains("P_peak_MPa"));
  EXPECT_FALSE(job["load"].contains("P_app_MPa"));
  EXPECT_TRUE(job["load"].contains("strain_rate_per_s"));
  EXPECT_TRUE(job["scene"].contains("size_mm"));
  EXPECT_TRUE(job["material"].contains("E_GPa"));
  // The echo is a job: validated again it is the job that ran (same hash).
  EXPECT_EQ(brisance::job_hash(brisance::validate_job(job)), r["provenance"]["job_hash"]);
  // Each n(s) and MPF once, under fragments.
  EXPECT_FALSE(r.contains("n_s"));
  EXPECT_FALSE(r.contains("mpf"));
  EXPECT_FALSE(r.contains("warnings"));
}

TEST_F(OutputsCli, UnsafeTimeStepIsRecordedAsAWarning) {
  write("job.json", kJob);
  const Outcome o = brisance({"run", "job.json", "--out", "run", "-q", "--set", "unsafe=true", "--set",
                              "run.dt_safety=1.05", "--set", "run.t_end_us=0.5", "--set", "run.max_energy_error=10"});
  const json r = result(dir_ / "run");
  ASSERT_TRUE(r.contains("warnings")) << o.err;
  ASSERT_EQ(r["warnings"].size(), 2u) << r["warnings"];  // above dt_crit is above the crushed zone's limit too
  EXPECT_TRUE(has(r["warnings"][0].get<std::string>(), "unsafe: run.dt_safety = 1.05")) << r["warnings"];
  EXPECT_TRUE(has(r["warnings"][1].get<std::string>(), "crushed zone:")) << r["warnings"];
  EXPECT_TRUE(has(read_text(dir_ / "run" / "log.txt"), "unsafe: run.dt_safety"));
}

TEST_F(OutputsCli, StepAboveTheCrushedZoneLimitIsWarned) {
  // Restitution 0.5: a densely crushed region is stable up to 0.806 dt_crit (stable_timestep.h).
  write("job.json", kJob);
  for (const auto& [safety, warned] : {std::pair{"0.85", true}, std::pair{"0.78", false}}) {
    const fs::path out = dir_ / (std::string("run_") + safety);
    const Outcome o = brisance({"run", "job.json", "--out", out.string(), "-q", "--set",
                                std::string("run.dt_safety=") + safety, "--set", "run.t_end_us=0.2"});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    const json r = result(out);
    EXPECT_EQ(r.contains("warnings"), warned) << safety << ": " << r.value("warnings", json());
    if (warned) {
      EXPECT_TRUE(has(r["warnings"][0].get<std::string>(), "crushed zone: dt = ")) << r["warnings"];
    }
    const json& st = r["stable_timestep"];
    EXPECT_NEAR(2.0 / (st["omega_crushed_zone_rad_s"].get<double>() * r["dt_crit_s"].get<double>()), 0.806, 0.002);
  }
}

TEST_F(OutputsCli, SweepRunsTheGridSummarisesAndResumes) {
  write("job.json", kJob);
  const std::vector<std::string> sweep = {"sweep", "job.json", "--out", "sw", "-q", "--set", "material.E_GPa=15,25",
                                          "--set", "run.dt_safety=0.4"};
  const Outcome first = brisance(sweep);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_TRUE(fs::exists(dir_ / "sw" / "point_001" / "result.json"));
  EXPECT_TRUE(fs::exists(dir_ / "sw" / "point_002" / "result.json"));
  EXPECT_TRUE(fs::exists(dir_ / "sw" / "packing.bpk")) << "no scene key swept: one shared packing";
  const auto rows = csv_rows(read_text(dir_ / "sw" / "summary.csv"));
  ASSERT_EQ(rows.size(), 3u);
  const auto& h = rows[0];
  EXPECT_EQ(rows[1][column(h, "material.E_GPa")], "15");
  EXPECT_EQ(rows[2][column(h, "material.E_GPa")], "25");
  EXPECT_EQ(rows[1][column(h, "status")], "succeeded");
  // Columns come from the results' scalars.
  for (const char* c : {"fragments.count", "fit.status", "state_hash", "energy.balance_error", "timing.wall_s"})
    column(h, c);
  const json p2 = result(dir_ / "sw" / "point_002");
  EXPECT_EQ(p2["job"]["material"]["E_GPa"], 25.0);
  EXPECT_EQ(p2["job"]["run"]["dt_safety"], 0.4);

  // Again: nothing is re-run.
  const auto stamp = fs::last_write_time(dir_ / "sw" / "point_001" / "result.json");
  const Outcome again = brisance(sweep);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_TRUE(has(again.err, "point 1 already finished")) << again.err;
  EXPECT_EQ(fs::last_write_time(dir_ / "sw" / "point_001" / "result.json"), stamp);

  // The shared packing changes no bit: the same grid building the scene in every point.
  std::vector<std::string> unshared = sweep;
  unshared[3] = "sw2";
  unshared.push_back("--no-shared-packing");
  ASSERT_EQ(brisance(unshared).exit_code, 0);
  EXPECT_FALSE(fs::exists(dir_ / "sw2" / "packing.bpk"));
  for (const char* p : {"point_001", "point_002"})
    EXPECT_EQ(result(dir_ / "sw" / p)["state_hash"], result(dir_ / "sw2" / p)["state_hash"]) << p;

  // Another grid into the same folder is refused.
  std::vector<std::string> other = sweep;
  other[6] = "material.E_GPa=15,30";
  const Outcome refused = brisance(other);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_TRUE(has(refused.err, "holds another sweep")) << refused.err;
}

TEST_F(OutputsCli, SweepRefusesABadPointBeforeRunningAny) {
  write("job.json", kJob);
  const Outcome o = brisance({"sweep", "job.json", "--out", "sw", "--set", "material.nu=0.2,0.7"});
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_TRUE(has(o.err, "point 2 (material.nu=0.7)")) << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "sw" / "point_001"));
  const Outcome listed = brisance({"sweep", "job.json", "--list", "--set", "scene.size_mm=[0.8,0.8,0.8],[1,1,1]",
                                   "--set", "seed=1,2"});
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  EXPECT_TRUE(has(listed.out, "point_004  scene.size_mm=[1,1,1] seed=2")) << listed.out;
  EXPECT_EQ(brisance({"sweep", "--help"}).exit_code, 0);
}

TEST_F(OutputsCli, PlotDrawsTheRunWithTitlesAndUnits) {
  write("job.json", kJob);
  ASSERT_EQ(brisance({"run", "job.json", "--out", "run", "-q"}).exit_code, 0);
  const Outcome o = brisance({"plot", "run", "--format", "both"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  for (const char* stem : {"fragment_size_distribution", "energy", "fracture"}) {
    const fs::path svg = dir_ / "run" / "plots" / (std::string(stem) + ".svg");
    ASSERT_TRUE(fs::exists(svg)) << svg;
    EXPECT_EQ(read_text(dir_ / "run" / "plots" / (std::string(stem) + ".png")).substr(1, 3), "PNG") << stem;
    EXPECT_TRUE(has(o.out, svg.filename().string()));
  }
  const std::string fsd = read_text(dir_ / "run" / "plots" / "fragment_size_distribution.svg");
  for (const char* words : {"Fragment size distribution n(s)", "fragment size s (particles per fragment)",
                            "n(s) (fragments per unit s)", "Mass passing fraction MPF(x)", "size x (mm)",
                            "simulated fragments"})
    EXPECT_TRUE(has(fsd, words)) << words;
  const std::string energy = read_text(dir_ / "run" / "plots" / "energy.svg");
  for (const char* words : {"Energy accounts", "simulated time t (µs)", "energy (J)", "kinetic_translational_J",
                            "balance error (dimensionless)"})
    EXPECT_TRUE(has(energy, words)) << words;
  EXPECT_TRUE(has(read_text(dir_ / "run" / "plots" / "fracture.svg"), "broken beams (count)"));

  const Outcome empty = brisance({"plot", "."});
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_TRUE(has(empty.err, "holds neither result.json nor history.csv")) << empty.err;
}

}  // namespace

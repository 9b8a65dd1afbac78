// `brisance sweep`: a grid of runs of one job, one folder per point, a summary CSV, resumable.
#include "engine/apps/cmd_sweep.h"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/api/run_files.h"
#include "engine/api/run_job.h"
#include "engine/api/scene_source.h"
#include "engine/apps/cli_args.h"
#include "engine/apps/job_input.h"
#include "engine/apps/run_session.h"
#include "engine/apps/sweep_grid.h"
#include "engine/apps/sweep_summary.h"
#include "engine/common/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/packing_file.h"
#include "engine/io/job_schema.h"
#include "engine/io/json_file.h"
#include "engine/io/overrides.h"
#include "engine/io/result_file.h"

namespace brisance {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kSweepUsage =
    "usage: brisance sweep JOB.json --set key.path=v1,v2,... [--set ...] [--out DIR]\n"
    "                      [--threads N] [--fresh] [--no-shared-packing] [--list] [--quiet]\n"
    "\n"
    "Runs JOB.json at every point of a grid: each --set with several values is an axis, the grid\n"
    "is their Cartesian product (the first axis varies slowest); a --set with one value applies\n"
    "to every point. Commas inside [...], {...} or \"...\" do not split values:\n"
    "  brisance sweep job.json --set material.E_GPa=10,20,40 --set run.dt_safety=0.3,0.5\n"
    "  brisance sweep job.json --set scene.size_mm=[2,2,2],[3,3,3]\n"
    "\n"
    "DIR (default sweeps/<job name>) gets:\n"
    "  point_001/ ...     one run folder per point (result.json, log.txt, history.csv, ...)\n"
    "  summary.csv        one row per point: the swept values, status, then every scalar of the\n"
    "                     point's result (estimators, fragments, fit, regions, swebrec, energy,\n"
    "                     timing, ...), rewritten after each point\n"
    "  sweep.json         the grid and each point's job_hash, to recognise the sweep again\n"
    "  packing.bpk        the shared packing (see below)\n"
    "\n"
    "Resumable: run the same command again and finished points are skipped, an interrupted point\n"
    "continues from its checkpoint (run.checkpoint_every_us, or the one written on Ctrl-C).\n"
    "When no axis changes the scene (no scene.* key; seed or replicas only for a packing that does\n"
    "not depend on the seed), the scene is built once into DIR/packing.bpk and every point reads it\n"
    "(scene.packing_file): the same bits as building it in each point, without the time.\n"
    "\n"
    "  --set KEY=V1,V2,... an axis (or, with one value, a fixed override), repeatable\n"
    "  --out DIR           the sweep's folder\n"
    "  --threads N         OpenMP threads for each run (results do not depend on it)\n"
    "  --fresh             run every point again, even the finished ones\n"
    "  --no-shared-packing build the scene in every point\n"
    "  --list              print the points and exit\n"
    "  --quiet, -q         no progress lines of the runs\n"
    "  --help, -h          this text\n"
    "\n"
    "Exit 0 every point succeeded, 2 bad job or option (nothing is run), 3 some point failed (the\n"
    "others still ran; see summary.csv), 4 interrupted (run the command again to continue).\n";

struct SweepOptions {
  std::string job_path, out_dir;
  std::vector<std::string> sets;
  int threads = 0;
  bool fresh = false, shared_packing = true, list = false, quiet = false, help = false;
};

SweepOptions parse_options(int argc, char** argv) {
  SweepOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    std::string value;
    if (cli::is_help(arg)) {
      o.help = true;
    } else if (arg == "--fresh") {
      o.fresh = true;
    } else if (arg == "--no-shared-packing") {
      o.shared_packing = false;
    } else if (arg == "--list") {
      o.list = true;
    } else if (arg == "--quiet" || arg == "-q") {
      o.quiet = true;
    } else if (cli::option_value(argc, argv, i, "--set", value)) {
      o.sets.push_back(value);
    } else if (cli::option_value(argc, argv, i, "--out", value)) {
      if (value.empty()) throw InputError("--out", "needs a directory name");
      o.out_dir = value;
    } else if (cli::option_value(argc, argv, i, "--threads", value)) {
      o.threads = static_cast<int>(cli::parse_int("--threads", value, 1, 4096));
    } else if (arg.size() > 1 && arg[0] == '-') {
      cli::unknown_option(arg, "sweep");
    } else if (o.job_path.empty()) {
      o.job_path = arg;
    } else {
      throw InputError(arg, "a second job file; `brisance sweep` takes one JOB.json");
    }
  }
  if (!o.help && o.job_path.empty()) throw InputError("JOB.json", "missing; usage: brisance sweep JOB.json --set key=v1,v2,...");
  return o;
}

/// Whether every point can read one packing built from the base job: no axis touches the
/// geometry, and the geometry does not follow the seed where the seed varies.
bool can_share_packing(const json& base, const std::vector<SweepAxis>& axes) {
  const json& scene = base["scene"];
  const bool geometry_follows_seed = scene["packing"] == "random" && scene["kind"] != "disk" &&
                                     scene["packing_file"].get<std::string>().empty();
  bool seeds_vary = base["replicas"].get<int>() > 1;
  for (const auto& a : axes) {
    if (a.key == "scene" || a.key.rfind("scene.", 0) == 0) return false;
    if (a.key == "seed" || a.key == "replicas") seeds_vary = true;
  }
  if (geometry_follows_seed && seeds_vary) return false;
  // A job that already reads a brisance packing file shares it as it is; a text packing is
  // converted once (its bonds are found once).
  const std::string file = scene["packing_file"].get<std::string>();
  return file.empty() || !looks_like_packing_file(file);
}

std::string joined(const std::vector<std::string>& parts, const char* sep) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : sep) + p;
  return out;
}

void write_text_atomically(const fs::path& path, const std::string& text) {
  AtomicFile f(path);
  f.write(text);
  f.commit();
}

/// The point's run: skipped when its folder holds this job's succeeded result, continued from
/// its checkpoint when it holds one of this job, else run afresh. Returns the exit code.
int run_point(int argc, char** argv, const SweepOptions& o, const json& job, const fs::path& dir, bool& skipped) {
  const std::string hash = job_hash(job);
  skipped = false;
  if (!o.fresh && run_files::finished_result(dir, hash)) {
    skipped = true;
    return 0;
  }
  SessionOptions session;
  session.out_dir = dir;
  session.threads = o.threads;
  session.quiet = o.quiet;
  session.command = "sweep point";
  session.job = job;
  std::error_code ec;
  if (fs::exists(dir / run_files::kCheckpoint, ec)) {
    CheckpointContents checkpoint = read_run_checkpoint(dir);
    if (checkpoint.run.value("job_hash", "") == hash && !o.fresh) {
      session.command = "sweep point (continuing from the checkpoint)";
      session.append_log = true;
      return run_session(argc, argv, session, [&](const RunControl& control) {
        return resume_job(std::move(checkpoint), dir, control);
      });
    }
    fs::remove(dir / run_files::kCheckpoint, ec);
  }
  return run_session(argc, argv, session, [&](const RunControl& control) { return run_job(job, control); });
}

}  // namespace

int cmd_sweep(int argc, char** argv) {
  const SweepOptions o = parse_options(argc, argv);
  if (o.help) {
    std::fputs(kSweepUsage, stdout);
    return 0;
  }
  std::vector<SweepAxis> axes;
  std::vector<std::string> fixed;
  for (const auto& text : o.sets) {
    SweepAxis axis = parse_sweep_axis(text);
    if (axis.values.size() == 1) fixed.push_back(axis.key + "=" + axis.values.front());
    else axes.push_back(std::move(axis));
  }
  const json raw = read_job_with_overrides(o.job_path, fixed);
  const json base = validate_job(raw);
  const std::vector<SweepPoint> points = sweep_points(axes);
  std::vector<std::string> keys;
  for (const auto& a : axes) keys.push_back(a.key);

  // Every point's job, validated before anything runs: a bad value fails the sweep at once.
  std::vector<json> jobs;
  for (const auto& p : points) {
    json job = raw;
    for (const auto& a : p.assignments) apply_override(job, a);
    try {
      jobs.push_back(validate_job(job));
    } catch (const InputError& e) {
      throw InputError(e.pointer(), "point " + std::to_string(p.index) + " (" + joined(p.assignments, ", ") +
                                        "): " + e.what());
    }
  }
  if (o.list) {
    for (std::size_t k = 0; k < points.size(); ++k)
      std::printf("%s  %s  job_hash %s\n", points[k].folder.c_str(), joined(points[k].assignments, " ").c_str(),
                  job_hash(jobs[k]).c_str());
    return 0;
  }

  const fs::path dir = fs::absolute(o.out_dir.empty() ? fs::path("sweeps") / sanitize_name(base["name"].get<std::string>())
                                                      : fs::path(o.out_dir)).lexically_normal();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("--out", "cannot create " + dir.string() + ": " + ec.message());
  const fs::path record_path = dir / "sweep.json";
  json record = {{"job", raw}, {"axes", axes_json(axes)}, {"points", json::array()}, {"shared_packing", nullptr}};
  if (fs::exists(record_path, ec) && !o.fresh) {
    const json before = read_json_file(record_path);
    if (before.value("job", json()) != raw || before.value("axes", json()) != record["axes"])
      throw InputError("--out", dir.string() + " holds another sweep (other job or grid; see its sweep.json); "
                                              "use another --out, or --fresh to run this one there");
  }

  // One packing for all points, when the grid leaves the geometry alone.
  const bool share = o.shared_packing && can_share_packing(base, axes);
  if (share) {
    const fs::path packing = dir / "packing.bpk";
    bool usable = false;
    if (fs::exists(packing, ec) && !o.fresh) {
      try {
        const json made = read_packing(packing).record;
        usable = made.value("scene", json()) == base["scene"] && made.value("seed", json()) == base["seed"];
      } catch (const InputError&) {
        // Damaged or of another version: built again below.
      }
    }
    if (!usable) {
      std::fprintf(stderr, "sweep: building the shared packing %s\n", packing.c_str());
      write_job_packing(base, packing);
    }
    record["shared_packing"] = packing.string();
    for (auto& job : jobs) {
      job["scene"]["packing_file"] = packing.string();
      job["scene"]["packing_format"] = "brisance";
      job = validate_job(job);
    }
  }
  for (std::size_t k = 0; k < points.size(); ++k)
    record["points"].push_back({{"point", points[k].index}, {"folder", points[k].folder},
                                {"set", points[k].assignments}, {"job_hash", job_hash(jobs[k])}});
  write_text_atomically(record_path, record.dump(2) + "\n");

  std::vector<SummaryRow> rows(points.size());
  const auto refresh_summary = [&] {
    for (std::size_t k = 0; k < points.size(); ++k) {
      SummaryRow& row = rows[k];
      row.point = points[k].index;
      row.folder = points[k].folder;
      row.values.clear();
      for (const auto& a : points[k].assignments) row.values.push_back(a.substr(a.find('=') + 1));
      const fs::path result = dir / points[k].folder / run_files::kResult;
      row.result = nullptr;
      row.status = "pending";
      if (fs::exists(result, ec)) {
        try {
          row.result = read_json_file(result);
          row.status = row.result.value("status", std::string("?"));
        } catch (const InputError&) {
          row.status = "unreadable";
        }
      }
    }
    write_text_atomically(dir / "summary.csv", summary_csv(keys, rows));
  };

  int failed = 0, skipped_count = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const fs::path point_dir = dir / points[k].folder;
    std::fprintf(stderr, "sweep: point %zu/%zu  %s\n", k + 1, points.size(), joined(points[k].assignments, " ").c_str());
    bool skipped = false;
    const int code = run_point(argc, argv, o, jobs[k], point_dir, skipped);
    if (skipped) {
      ++skipped_count;
      std::fprintf(stderr, "sweep: point %zu already finished\n", k + 1);
    }
    if (code == kExitInterrupted) {
      refresh_summary();
      std::fprintf(stderr, "sweep: interrupted at point %zu; run the same command again to continue\n", k + 1);
      return kExitInterrupted;
    }
    if (code != 0) ++failed;
    refresh_summary();
  }
  std::printf("sweep      %s\n", dir.c_str());
  std::printf("points     %zu   (%d already finished, %d failed)\n", points.size(), skipped_count, failed);
  std::printf("summary    %s\n", (dir / "summary.csv").c_str());
  return failed > 0 ? 3 : 0;
}

}  // namespace brisance

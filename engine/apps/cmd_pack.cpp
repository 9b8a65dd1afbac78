// `brisance pack`: build a scene once, write it, and let many runs read it back.
#include "engine/apps/cmd_pack.h"

#include <omp.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/api/scene_source.h"
#include "engine/apps/cli_args.h"
#include "engine/apps/job_input.h"
#include "engine/common/error.h"

namespace brisance {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPackUsage =
    "usage: brisance pack JOB.json --out FILE [--set key.path=value ...] [--threads N]\n"
    "\n"
    "Builds the scene of JOB.json once - the packing (with the job's seed), the beams, the crack\n"
    "cut and the surface tags - and writes it to FILE, a brisance packing file (binary, SI units,\n"
    "versioned, with a CRC-32). Runs then read it instead of packing again:\n"
    "\n"
    "  brisance run JOB.json --set scene.packing_file=FILE\n"
    "\n"
    "gives the same bits (state_hash) as building the scene in place. The job reading the file must\n"
    "describe the same scene (only scene.beam_width_factor and scene.quiet_mantle may differ); its\n"
    "material and seed give the masses and the weak beams, so one packing serves runs of other\n"
    "materials, loads and seeds (the weak beams follow the seed; the positions stay the file's).\n"
    "A job whose scene.packing_file names a CSV, LAMMPS or Yade file is converted: FILE then holds\n"
    "those spheres with their beams.\n"
    "\n"
    "  --out FILE          the packing file to write (replaced atomically)\n"
    "  --set PATH=VALUE    override one job field by its dotted path, repeatable\n"
    "  --threads N         OpenMP threads for the packing (the result does not depend on it)\n"
    "  --help, -h          this text\n"
    "\n"
    "Exit 0 ok, 2 bad job, option or output path (nothing is written).\n";

struct PackOptions {
  std::string job_path, out;
  std::vector<std::string> sets;
  int threads = 0;
  bool help = false;
};

PackOptions parse_options(int argc, char** argv) {
  PackOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    std::string value;
    if (cli::is_help(arg)) {
      o.help = true;
    } else if (cli::option_value(argc, argv, i, "--out", value)) {
      if (value.empty()) throw InputError("--out", "needs a file name");
      o.out = value;
    } else if (cli::option_value(argc, argv, i, "--set", value)) {
      o.sets.push_back(value);
    } else if (cli::option_value(argc, argv, i, "--threads", value)) {
      o.threads = static_cast<int>(cli::parse_int("--threads", value, 1, 4096));
    } else if (arg.size() > 1 && arg[0] == '-') {
      cli::unknown_option(arg, "pack");
    } else if (o.job_path.empty()) {
      o.job_path = arg;
    } else {
      throw InputError(arg, "a second job file; `brisance pack` takes one JOB.json");
    }
  }
  if (o.help) return o;
  if (o.job_path.empty()) throw InputError("JOB.json", "missing; usage: brisance pack JOB.json --out FILE");
  if (o.out.empty()) throw InputError("--out", "missing; where should the packing go? e.g. --out packing.bpk");
  return o;
}

}  // namespace

int cmd_pack(int argc, char** argv) {
  const PackOptions options = parse_options(argc, argv);
  if (options.help) {
    std::fputs(kPackUsage, stdout);
    return 0;
  }
  const nlohmann::json job = load_job(options.job_path, options.sets);
  std::error_code ec;
  const fs::path out = fs::absolute(options.out, ec).lexically_normal();
  if (fs::is_directory(out, ec)) throw InputError("--out", out.string() + " is a directory; give a file name");
  if (!job["scene"]["packing_file"].get<std::string>().empty() &&
      fs::equivalent(job["scene"]["packing_file"].get<std::string>(), out, ec))
    throw InputError("--out", out.string() + " is the job's own scene.packing_file; write to another file");
  if (options.threads > 0) omp_set_num_threads(options.threads);

  const auto t0 = std::chrono::steady_clock::now();
  const nlohmann::json record = write_job_packing(job, out);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double mib = static_cast<double>(fs::file_size(out, ec)) / (1 << 20);
  std::printf("packing    %s\n", out.c_str());
  std::printf("particles  %llu   beams %llu   d_min %.4g mm   d_max %.4g mm\n",
              static_cast<unsigned long long>(record["particles"].get<std::uint64_t>()),
              static_cast<unsigned long long>(record["beams"].get<std::uint64_t>()),
              record["d_min_m"].get<double>() * 1e3, record["d_max_m"].get<double>() * 1e3);
  std::printf("built in   %.3g s   (file %.3g MiB)\n", wall_s, mib);
  std::printf("use it     brisance run %s --set scene.packing_file=%s\n", options.job_path.c_str(), out.c_str());
  return 0;
}

}  // namespace brisance

#include "engine/api/run_files.h"

#include <fstream>

#include "engine/common/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/json_file.h"

namespace brisance::run_files {

namespace fs = std::filesystem;

std::size_t clear_outputs(const fs::path& dir) {
  std::size_t removed = 0;
  std::error_code ec;
  for (const char* name : {kResult, kHistory, kFragments, kProgress, kCheckpoint, kPvd})
    if (fs::remove(dir / name, ec)) ++removed;
  if (fs::is_directory(dir / kVtkDir, ec))
    for (const auto& f : fs::directory_iterator(dir / kVtkDir, ec)) {
      const std::string name = f.path().filename().string();
      if (name.rfind("step_", 0) == 0 && f.path().extension() == ".vtp" && fs::remove(f.path(), ec))
        ++removed;
    }
  return removed;
}

void write_progress(const fs::path& dir, const nlohmann::json& progress) {
  AtomicFile f(dir / kProgress);
  f.write(progress.dump(2) + "\n");
  f.commit(false);
}

std::optional<Progress> read_progress(const fs::path& dir) {
  std::ifstream in(dir / kProgress);
  if (!in) return std::nullopt;
  const nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
  if (!doc.is_object()) return std::nullopt;
  Progress p;
  p.fraction = doc.value("fraction", 0.0);
  p.simulated_us = doc.value("simulated_us", 0.0);
  p.t_end_us = doc.value("t_end_us", 0.0);
  p.eta_s = doc.value("eta_s", 0.0);
  p.particle_steps_per_s = doc.value("particle_steps_per_s", 0.0);
  p.broken_beams = doc.value("broken_beams", std::uint64_t{0});
  p.step = doc.value("step", std::uint64_t{0});
  p.replica = doc.value("replica", 0);
  return p;
}

std::optional<nlohmann::json> finished_result(const fs::path& dir, const std::string& job_hash) {
  std::error_code ec;
  if (!fs::is_regular_file(dir / kResult, ec)) return std::nullopt;
  try {
    nlohmann::json r = read_json_file(dir / kResult);
    if (r.value("status", "") == "succeeded" && r.contains("provenance") &&
        r["provenance"].value("job_hash", "") == job_hash)
      return r;
  } catch (const InputError&) {
  }
  return std::nullopt;
}

}  // namespace brisance::run_files

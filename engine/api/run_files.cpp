#include "engine/api/run_files.h"

#include "engine/io/atomic_file.h"

namespace brisance::run_files {

namespace fs = std::filesystem;

std::size_t clear_outputs(const fs::path& dir) {
  std::size_t removed = 0;
  std::error_code ec;
  for (const char* name : {kResult, kHistory, kProgress, kCheckpoint, kPvd})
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

}  // namespace brisance::run_files

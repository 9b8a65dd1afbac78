#include "engine/io/result_file.h"

#include "engine/io/job_schema.h"
#include "engine/io/json_file.h"
#include "engine/common/version.h"


namespace brisance {

std::filesystem::path write_result(const std::filesystem::path& dir, const nlohmann::json& result) {
  const std::filesystem::path path = dir / "result.json";
  write_json_file_atomic(path, result);
  return path;
}

nlohmann::json make_provenance(const nlohmann::json& validated_job, int threads) {
  return {{"version", version()},
          {"git_commit", git_commit()},
          {"seed", validated_job.value("seed", 1)},
          {"threads", threads},
          {"job_hash", job_hash(validated_job)}};
}

std::string sanitize_name(const std::string& name) {
  std::string out;
  bool pending_sep = false;
  for (char c : name) {
    const bool keep = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '-';
    if (!keep) {
      pending_sep = true;
      continue;
    }
    if (pending_sep && !out.empty()) out += '_';
    pending_sep = false;
    out += c;
  }
  // No hidden names and no "..": drop leading dots (and the separators between them).
  while (!out.empty() && (out.front() == '.' || out.front() == '_')) out.erase(out.begin());
  if (out.size() > 100) out.resize(100);
  return out.empty() ? "unnamed" : out;
}

}  // namespace brisance

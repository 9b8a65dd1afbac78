#include "engine/apps/job_input.h"

#include <filesystem>
#include <iostream>
#include <iterator>

#include "engine/common/error.h"
#include "engine/io/job_schema.h"
#include "engine/io/json_file.h"
#include "engine/io/overrides.h"

namespace brisance {

namespace {

nlohmann::json read_job(const std::string& path) {
  if (path == "-") {
    std::string text((std::istreambuf_iterator<char>(std::cin)), std::istreambuf_iterator<char>());
    return parse_json_text(text, "<stdin>");
  }
  return read_json_file(path);
}

}  // namespace

nlohmann::json read_job_with_overrides(const std::string& path, const std::vector<std::string>& sets) {
  nlohmann::json job = read_job(path);
  if (!job.is_object()) throw InputError("/", "a job must be a JSON object ({...})");
  for (const auto& assignment : sets) apply_override(job, assignment);
  if (job.contains("scene") && job["scene"].is_object()) {
    auto& scene = job["scene"];
    if (scene.contains("packing_file") && scene["packing_file"].is_string()) {
      const std::string file = scene["packing_file"].get<std::string>();
      if (!file.empty() && std::filesystem::path(file).is_relative())
        scene["packing_file"] = std::filesystem::absolute(file).lexically_normal().string();
    }
  }
  return job;
}

nlohmann::json load_job(const std::string& path, const std::vector<std::string>& sets) {
  return validate_job(read_job_with_overrides(path, sets));
}

}  // namespace brisance

#include "server/job_record.h"

#include <chrono>
#include <cmath>
#include <ctime>

namespace brisance::server {

const char* to_string(JobState s) {
  switch (s) {
    case JobState::queued: return "queued";
    case JobState::running: return "running";
    case JobState::succeeded: return "succeeded";
    case JobState::failed: return "failed";
    case JobState::cancelled: return "cancelled";
  }
  return "unknown";
}

std::optional<JobState> parse_job_state(const std::string& s) {
  for (JobState st : {JobState::queued, JobState::running, JobState::succeeded, JobState::failed,
                      JobState::cancelled})
    if (s == to_string(st)) return st;
  return std::nullopt;
}

double now_unix_s() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

std::string iso8601_utc(double unix_s) {
  auto whole = static_cast<std::time_t>(std::floor(unix_s));
  int ms = static_cast<int>((unix_s - std::floor(unix_s)) * 1000.0);
  std::tm tm{};
  gmtime_r(&whole, &tm);
  char buf[40];
  std::size_t n = std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  std::snprintf(buf + n, sizeof buf - n, ".%03dZ", ms);
  return buf;
}

}  // namespace brisance::server

#include "server/executors/job_spool.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "engine/io/json_file.h"
#include "server/job_record.h"

namespace brisance::server {

namespace fs = std::filesystem;

namespace {

std::string read_tail(const fs::path& p, std::size_t max_bytes) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return "";
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff start = size > static_cast<std::streamoff>(max_bytes) ? size - static_cast<std::streamoff>(max_bytes) : 0;
  in.seekg(start);
  std::string s(static_cast<std::size_t>(size - start), '\0');
  in.read(s.data(), static_cast<std::streamsize>(s.size()));
  return s;
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  return s.substr(i);
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

std::string telling_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last, last_error;
  while (std::getline(in, line)) {
    line = trim(line);
    if (line.empty() || starts_with(line, "--- ")) continue;
    last = line;
    if (starts_with(line, "error:") || starts_with(line, "run failed:") ||
        starts_with(line, "internal error:") || starts_with(line, "terminate called") ||
        line.find("error:") != std::string::npos || starts_with(line, "libgomp:"))
      last_error = line;
  }
  std::string out = last_error.empty() ? last : last_error;
  if (out.size() > 400) out = out.substr(0, 397) + "...";
  return out;
}

JobSpool::JobSpool(fs::path root) : root_(std::move(root)) {
  std::error_code ec;
  fs::create_directories(root_, ec);
  if (ec || !fs::is_directory(root_))
    throw std::runtime_error("cannot create the spool folder " + root_.string() + ": " +
                             (ec ? ec.message() : "not a directory"));
  root_ = fs::absolute(root_);
}

fs::path JobSpool::job_dir(std::int64_t id) const { return root_ / ("job-" + std::to_string(id)); }

fs::path JobSpool::run_dir(std::int64_t id) const { return job_dir(id) / "run"; }

fs::path JobSpool::prepare(std::int64_t id, const std::string& spec_json) const {
  const fs::path dir = job_dir(id);
  fs::create_directories(dir);
  // The folder of another job with this id (a database started over on the same spool): its
  // run's checkpoint and result are not this job's to resume or store.
  std::ifstream old(dir / "spec.json");
  if (old) {
    std::stringstream text;
    text << old.rdbuf();
    if (text.str() != spec_json + "\n") {
      std::error_code ec;
      fs::remove_all(run_dir(id), ec);
    }
  }
  write_file_atomic(dir / "spec.json", spec_json + "\n");
  return dir;
}

std::optional<nlohmann::json> JobSpool::result(std::int64_t id) const {
  std::ifstream in(run_dir(id) / "result.json");
  if (!in) return std::nullopt;
  nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
  if (!doc.is_object()) return std::nullopt;
  return doc;
}

void JobSpool::forget_result(std::int64_t id) const {
  std::error_code ec;
  fs::remove(run_dir(id) / "result.json", ec);
}

std::optional<nlohmann::json> JobSpool::finished_result(std::int64_t id,
                                                        const std::string& spec_hash) const {
  auto doc = result(id);
  if (!doc || doc->value("status", "") != "succeeded") return std::nullopt;
  const nlohmann::json::json_pointer hash("/provenance/job_hash");
  if (!doc->contains(hash) || !doc->at(hash).is_string() || doc->at(hash).get<std::string>() != spec_hash)
    return std::nullopt;
  return doc;
}

std::string JobSpool::stderr_reason(std::int64_t id) const {
  return telling_line(read_tail(job_dir(id) / "stderr.txt", 8192));
}

void JobSpool::mark_attempt(std::int64_t id, int attempt, const std::string& what) const {
  const std::string line = "--- " + iso8601_utc(now_unix_s()) + " attempt " +
                           std::to_string(attempt) + ": " + what + "\n";
  for (const char* name : {"stdout.txt", "stderr.txt"}) {
    std::ofstream out(job_dir(id) / name, std::ios::app);
    out << line;
  }
}

void JobSpool::remove(std::int64_t id) const {
  std::error_code ec;
  fs::remove_all(job_dir(id), ec);
}

SpoolLock::SpoolLock(const fs::path& dir) {
  fd_ = ::open((dir / "lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), (dir / "lock").string());
}

SpoolLock::~SpoolLock() {
  if (fd_ >= 0) ::close(fd_);
}

bool SpoolLock::acquire(double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return true;
    if (errno != EWOULDBLOCK && errno != EINTR)
      throw std::system_error(errno, std::generic_category(), "flock");
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

}  // namespace brisance::server

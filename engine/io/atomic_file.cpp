#include "engine/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "engine/common/error.h"

namespace brisance {

namespace {
constexpr std::size_t kBufferBytes = 1 << 20;
std::string system_error_text(int err) { return std::strerror(err); }
}  // namespace

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  const std::string where = path_.string();
  std::filesystem::path dir = path_.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(where, "cannot create directory " + dir.string() + ": " + ec.message());
  // Same directory, so rename() is atomic; the pid keeps concurrent writers apart.
  std::string tmp_name = ".";  // appended piecewise: GCC 12 warns falsely on a + chain here
  tmp_name += path_.filename().string();
  tmp_name += ".tmp.";
  tmp_name += std::to_string(::getpid());
  tmp_ = dir / tmp_name;
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(where, "cannot create " + tmp_.string() + ": " + system_error_text(errno));
  buffer_.reserve(kBufferBytes);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(tmp_.c_str());
}

void AtomicFile::write_all(const char* data, std::size_t left) {
  while (left > 0) {
    const ssize_t n = ::write(fd_, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path_.string(), "cannot write " + tmp_.string() + ": " + system_error_text(errno));
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
}

void AtomicFile::flush_buffer() {
  write_all(buffer_.data(), buffer_.size());
  buffer_.clear();
}

void AtomicFile::write(const void* data, std::size_t bytes) {
  if (buffer_.size() + bytes > kBufferBytes) flush_buffer();
  if (bytes >= kBufferBytes)
    write_all(static_cast<const char*>(data), bytes);
  else
    buffer_.append(static_cast<const char*>(data), bytes);
}

void AtomicFile::commit(bool durable) {
  const std::string where = path_.string();
  flush_buffer();
  if ((durable && ::fsync(fd_) != 0) || ::close(fd_) != 0) {
    fd_ = -1;
    throw InputError(where, "cannot flush " + tmp_.string() + ": " + system_error_text(errno));
  }
  fd_ = -1;
  if (::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw InputError(where, "cannot rename " + tmp_.string() + " to " + where + ": " + system_error_text(errno));
  committed_ = true;
  if (!durable) return;
  // Make the rename itself durable.
  std::filesystem::path dir = path_.parent_path();
  if (dir.empty()) dir = ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace brisance

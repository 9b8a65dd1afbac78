#pragma once
// A file that appears whole or not at all: written to a temporary file in the same directory,
// then fsync'ed and renamed over the target, and the directory fsync'ed. Readers see the old
// file or the new one, never a part, and a crash (even SIGKILL) mid-write leaves the old one.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace brisance {

class AtomicFile {
 public:
  /// Creates missing parent directories and the temporary file. Throws InputError(path, ...)
  /// naming the system error when it cannot.
  explicit AtomicFile(std::filesystem::path path);
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const void* data, std::size_t bytes);
  void write(std::string_view s) { write(s.data(), s.size()); }
  /// Flushes, renames over the target. `durable`: fsync the data and the directory first (for
  /// results and checkpoints; a progress file that is rewritten every second skips it).
  void commit(bool durable = true);

 private:
  void write_all(const char* data, std::size_t bytes);
  void flush_buffer();
  std::filesystem::path path_, tmp_;
  int fd_ = -1;
  std::string buffer_;
  bool committed_ = false;
};

}  // namespace brisance

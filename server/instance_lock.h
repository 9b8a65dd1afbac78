#pragma once
// One service process per database: crash recovery treats every `running` job as orphaned, which
// is only true when no other live process is running them. An flock on the database file itself
// enforces that. It follows the file, not its name, so a symlink, a hard link, a relative path or
// a bind mount of the same database meets the same lock; the kernel releases it when the process
// dies, even by SIGKILL. (flock and SQLite's own fcntl locks do not interact on Linux; the
// descriptor stays open for the life of the service, so closing it never drops SQLite's locks.)
#include <string>

namespace brisance::server {

class InstanceLock {
 public:
  /// Opens (creating it empty if missing) and locks `db_path`. Throws StoreError when another
  /// process holds the lock.
  explicit InstanceLock(const std::string& db_path);
  ~InstanceLock();
  InstanceLock(const InstanceLock&) = delete;
  InstanceLock& operator=(const InstanceLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace brisance::server

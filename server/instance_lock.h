#pragma once
// One service process per database: crash recovery treats every `running` job as orphaned, which
// is only true when no other live process is running them. An flock on DB.lock enforces that;
// the kernel releases it when the process dies, even by SIGKILL.
#include <string>

namespace brisance::server {

class InstanceLock {
 public:
  /// Throws StoreError when another process holds the lock for `db_path`.
  explicit InstanceLock(const std::string& db_path);
  ~InstanceLock();
  InstanceLock(const InstanceLock&) = delete;
  InstanceLock& operator=(const InstanceLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace brisance::server

#include "server/instance_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "server/sqlite_db.h"

namespace brisance::server {

InstanceLock::InstanceLock(const std::string& db_path) {
  // An empty file is a valid empty SQLite database, so creating it here is harmless.
  fd_ = ::open(db_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw StoreError("cannot open " + db_path + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw StoreError("another brisance serve is using " + db_path +
                       " (it holds a lock on the file); stop it first or use another --db");
    throw StoreError("cannot lock " + db_path + ": " + std::strerror(err));
  }
}

InstanceLock::~InstanceLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

}  // namespace brisance::server

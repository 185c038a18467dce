// One writer per output directory: an exclusive advisory lock (flock) on a file inside it, held until the
// process ends or the lock is destroyed. The holder writes its PID into the file so that a refused second
// writer can name it. The kernel drops the lock when the holder dies, so a killed run never leaves a stale
// lock behind.
#pragma once
#include <stdexcept>
#include <string>

namespace stribeck {

struct DirectoryLockError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class DirectoryLock {
 public:
  // `what` names the directory in messages (e.g. "output.directory = 'runs/x'"); `holder` the kind of
  // process that holds such locks ("stribeck run"). Throws DirectoryLockError when another process holds it.
  DirectoryLock(const std::string& directory, const std::string& file_name, const std::string& what,
                const std::string& holder);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace stribeck

namespace stribeck {

// Whether a live process on this machine holds the lock `file_name` in `directory`: the PID the holder wrote
// has the lock file open. Read from /proc, without touching the lock, so that asking can never refuse the
// holder (a probe with flock would, were the holder starting at that moment).
bool directory_lock_held_here(const std::string& directory, const std::string& file_name);

}  // namespace stribeck

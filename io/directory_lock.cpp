#include "io/directory_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace stribeck {

namespace {
std::string read_holder(int fd) {
  char text[32] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return "";
  std::string pid(text, static_cast<std::size_t>(n));
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid;
}
}  // namespace

DirectoryLock::DirectoryLock(const std::string& directory, const std::string& file_name, const std::string& what,
                             const std::string& holder) {
  const std::string path = directory + "/" + file_name;
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw DirectoryLockError(what + ": cannot create the lock file (" + std::strerror(errno) + ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const std::string pid = read_holder(fd_);
    ::close(fd_);
    fd_ = -1;
    throw DirectoryLockError(what + ": another " + holder + " is writing to it" +
                             (pid.empty() ? std::string() : " (process " + pid + ")") +
                             "; wait for it to end, stop it, or choose another directory");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    const ssize_t written = ::pwrite(fd_, pid.data(), pid.size(), 0);
    (void)written;  // the PID is only for the message of a refused second writer
  }
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

bool directory_lock_held_here(const std::string& directory, const std::string& file_name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path lock = fs::canonical(fs::path(directory) / file_name, ec);
  if (ec) return false;
  std::ifstream in(lock);
  long pid = 0;
  if (!(in >> pid) || pid <= 0) return false;
  const fs::path fds = "/proc/" + std::to_string(pid) + "/fd";
  for (fs::directory_iterator it(fds, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code link_ec;
    if (fs::read_symlink(it->path(), link_ec) == lock) return true;
  }
  return false;
}

}  // namespace stribeck

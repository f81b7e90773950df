#include "jobs/store/data_folder_lock.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace porodem {

namespace fs = std::filesystem;

DataFolderLocked::DataFolderLocked(const std::string& folder, pid_t holder)
    : std::runtime_error("data folder " + folder + " is in use by another porodem process" +
                         (holder > 0 ? " (PID " + std::to_string(holder) + ")" : std::string()) +
                         ": stop it first, or give this one another --data folder"),
      holder_(holder) {}

std::string DataFolderLock::lock_file(const std::string& folder) {
  return (fs::path(folder) / "porodem.lock").string();
}

DataFolderLock::DataFolderLock(const std::string& folder) {
  fs::create_directories(folder);
  const std::string path = lock_file(folder);
  // O_CLOEXEC: a child (sbatch, a shell) must not inherit, and so keep, the lock.
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[32] = {};
    const auto n = ::pread(fd_, buf, sizeof buf - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK)
      throw std::runtime_error("cannot lock " + path + ": " + std::strerror(err));
    throw DataFolderLocked(folder, n > 0 ? static_cast<pid_t>(std::atol(buf)) : 0);
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  // Without the PID the lock still holds; only a refused second start's message is poorer.
  [[maybe_unused]] const bool written =
      ::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, pid.data(), pid.size(), 0) > 0;
}

DataFolderLock::~DataFolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

}  // namespace porodem

// One service per data folder: an exclusive flock(2) on <data>/porodem.lock, held for the
// life of the object (of the process, in `porodem serve`). The kernel drops it when the
// process dies, kill -9 included, so a crash never leaves a stale lock behind. The file
// holds the owner's PID, which the refusal names.
#pragma once

#include <stdexcept>
#include <string>

#include <sys/types.h>

namespace porodem {

// Another process holds the folder. `holder_pid()` is 0 when it could not be read.
class DataFolderLocked : public std::runtime_error {
 public:
  DataFolderLocked(const std::string& folder, pid_t holder);
  pid_t holder_pid() const { return holder_; }

 private:
  pid_t holder_;
};

class DataFolderLock {
 public:
  // Creates the folder when missing. Throws DataFolderLocked, or std::runtime_error when
  // the lock file cannot be opened.
  explicit DataFolderLock(const std::string& folder);
  ~DataFolderLock();
  DataFolderLock(const DataFolderLock&) = delete;
  DataFolderLock& operator=(const DataFolderLock&) = delete;

  static std::string lock_file(const std::string& folder);

 private:
  int fd_ = -1;
};

}  // namespace porodem

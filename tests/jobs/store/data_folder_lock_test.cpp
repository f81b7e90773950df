// One owner per data folder: a second lock (in this process or another) is refused with the
// folder and the holder's PID; the kernel releases it when the holder dies, kill -9 too.
#include "jobs/store/data_folder_lock.hpp"

#include <csignal>
#include <fstream>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "jobs/service_fixture.hpp"
#include "jobs/temp_dir.hpp"

namespace porodem {
namespace {

TEST(DataFolderLock, SecondOwnerIsRefusedWithFolderAndPid) {
  const auto dir = testing::fresh_dir("lock");
  DataFolderLock first(dir);
  try {
    DataFolderLock second(dir);
    FAIL() << "a second lock on " << dir << " was granted";
  } catch (const DataFolderLocked& e) {
    EXPECT_EQ(e.holder_pid(), getpid());
    const std::string m = e.what();
    EXPECT_NE(m.find(dir), std::string::npos) << m;
    EXPECT_NE(m.find("PID " + std::to_string(getpid())), std::string::npos) << m;
  }
}

TEST(DataFolderLock, ReleasedWithItsOwner) {
  const auto dir = testing::fresh_dir("lock");
  { DataFolderLock first(dir); }
  EXPECT_NO_THROW(DataFolderLock again(dir));
}

TEST(DataFolderLock, KilledHolderLeavesNoStaleLock) {
  const auto dir = testing::fresh_dir("lock");
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  if (child == 0) {
    DataFolderLock held(dir);
    [[maybe_unused]] auto n = write(ready[1], "x", 1);
    pause();
    _exit(0);
  }
  char c;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  try {
    DataFolderLock refused(dir);
    ADD_FAILURE() << "the child's lock was not seen";
  } catch (const DataFolderLocked& e) {
    EXPECT_EQ(e.holder_pid(), child);
  }
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_NO_THROW(DataFolderLock after(dir));
  close(ready[0]);
  close(ready[1]);
}

TEST(DataFolderLock, SecondServiceOnTheFolderDoesNotStart) {
  const auto dir = testing::fresh_dir("lock");
  auto first = testing::make_service(dir);
  EXPECT_THROW(testing::make_service(dir), DataFolderLocked);
  first.reset();
  EXPECT_NO_THROW(testing::make_service(dir));
}

}  // namespace
}  // namespace porodem

// Atomic writes: a regular file is replaced by rename (a new inode, the old content whole
// until then); a symlink, device, FIFO or folder in the target's place is refused and
// left as it was; temporary files carry the writer's pid, and those of dead writers are
// removed by the next write beside them while a live writer's are kept.
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "tests/support/files.h"
#include "tests/support/input_error.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;
using fslab::testing::slurp;
using fslab::testing::namesIn;
using fslab::testing::errorOf;
using ::testing::HasSubstr;

// A process id that was just used and is free again.
pid_t deadPid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fslab::testing::freshTempDir("fslab-atomic-file");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A temporary file as a writer with process `pid` names it, last touched `age` ago.
  fs::path leaveTemporary(const std::string& target, pid_t pid, std::chrono::seconds age, bool folder = false) {
    const fs::path p = dir_ / ("." + target + ".fslab-tmp." + std::to_string(pid) + ".0123456789abcdef.csv");
    if (folder) {
      fs::create_directories(p / "inner");
      std::ofstream(p / "inner" / "x") << "x";
    } else {
      std::ofstream(p) << std::string(1000, 'x');
    }
    fs::last_write_time(p, fs::file_time_type::clock::now() - age);
    return p;
  }
  fs::path dir_;
};

TEST_F(AtomicFile, ReplacesARegularFileByRename) {
  const fs::path out = dir_ / "out.csv";
  std::ofstream(out) << "old";
  struct stat before {};
  ASSERT_EQ(::stat(out.c_str(), &before), 0);
  writeFileAtomic(out, [&](const fs::path& tmp) {
    EXPECT_EQ(slurp(out), "old");  // untouched while the new one is written
    std::ofstream(tmp) << "new";
  });
  struct stat after {};
  ASSERT_EQ(::stat(out.c_str(), &after), 0);
  EXPECT_EQ(slurp(out), "new");
  EXPECT_NE(before.st_ino, after.st_ino);
  EXPECT_EQ(namesIn(dir_), std::set<std::string>{"out.csv"});
}

TEST_F(AtomicFile, TemporaryNameCarriesTheTargetPidAndExtension) {
  fs::path seen;
  writeFileAtomic(dir_ / "heights.csv", [&](const fs::path& tmp) {
    seen = tmp;
    EXPECT_TRUE(fs::is_regular_file(tmp));  // created empty, owned by this write
    std::ofstream(tmp) << "x";
  });
  EXPECT_EQ(seen.parent_path(), dir_);
  const std::regex name("\\.heights\\.csv\\.fslab-tmp\\." + std::to_string(::getpid()) + "\\.[0-9a-f]{16}\\.csv");
  EXPECT_TRUE(std::regex_match(seen.filename().string(), name)) << seen;
}

TEST_F(AtomicFile, FailedWriteLeavesTheOldFileAndNoTemporary) {
  const fs::path out = dir_ / "out.csv";
  std::ofstream(out) << "old";
  EXPECT_THROW(writeFileAtomic(out, [](const fs::path& tmp) {
                 std::ofstream(tmp) << "half";
                 throw InputError("disk full");
               }),
               InputError);
  EXPECT_EQ(slurp(out), "old");
  EXPECT_EQ(namesIn(dir_), std::set<std::string>{"out.csv"});
}

TEST_F(AtomicFile, SymlinkTargetIsRefusedNotFollowedNorReplaced) {
  std::ofstream(dir_ / "precious.csv") << "keep";
  fs::create_symlink(dir_ / "precious.csv", dir_ / "link.csv");
  EXPECT_THAT(errorOf([&] { writeFileAtomic(dir_ / "link.csv", "new"); }),
              HasSubstr((dir_ / "link.csv").string() + ": is a symlink"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.csv"));
  EXPECT_EQ(slurp(dir_ / "precious.csv"), "keep");
  EXPECT_EQ(namesIn(dir_), (std::set<std::string>{"link.csv", "precious.csv"}));
}

TEST_F(AtomicFile, FifoAndFolderTargetsAreRefusedAndKept) {
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  EXPECT_THAT(errorOf([&] { writeFileAtomic(dir_ / "fifo", "new"); }), HasSubstr("is a FIFO"));
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(dir_ / "fifo")));
  fs::create_directories(dir_ / "sub");
  EXPECT_THAT(errorOf([&] { writeFileAtomic(dir_ / "sub", "new"); }), HasSubstr("is a folder"));
  EXPECT_TRUE(fs::is_directory(dir_ / "sub"));
  EXPECT_EQ(namesIn(dir_), (std::set<std::string>{"fifo", "sub"}));
}

TEST_F(AtomicFile, DeviceTargetIsRefusedAndKept) {
  // A device node of our own (as /dev/full: 1, 7): the real one is never a test's target.
  const fs::path dev = dir_ / "full";
  if (::mknod(dev.c_str(), S_IFCHR | 0600, makedev(1, 7)) != 0) GTEST_SKIP() << "mknod needs root";
  EXPECT_THAT(errorOf([&] { writeFileAtomic(dev, "new"); }), HasSubstr(dev.string() + ": is a device"));
  EXPECT_TRUE(fs::is_character_file(fs::symlink_status(dev)));
}

TEST_F(AtomicFile, NextWriteRemovesDeadWritersTemporariesAndKeepsLiveOnes) {
  const auto old = 2 * kStaleTemporaryAge;
  const fs::path dead_file = leaveTemporary("heights.csv", deadPid(), old);
  const fs::path dead_folder = leaveTemporary("scene", deadPid(), old, /*folder=*/true);
  const fs::path dead_other_name = leaveTemporary("grid.csv", deadPid(), old);
  const fs::path dead_but_fresh = leaveTemporary("heights.csv", deadPid(), std::chrono::seconds(0));
  const pid_t live = ::fork();
  if (live == 0) {
    ::pause();
    ::_exit(0);
  }
  const fs::path live_old = leaveTemporary("heights.csv", live, old);
  const fs::path mine = leaveTemporary("heights.csv", ::getpid(), old);
  // Names that only look like ours stay: no pid, no leading dot, pid 0.
  const std::vector<fs::path> users{dir_ / ".heights.csv.fslab-tmp.notapid.csv",
                                    dir_ / ("heights.csv.fslab-tmp." + std::to_string(deadPid()) + ".x"),
                                    dir_ / ".x.fslab-tmp.0.a"};
  for (const fs::path& p : users) {
    std::ofstream(p) << "user";
    fs::last_write_time(p, fs::file_time_type::clock::now() - old);
  }

  writeFileAtomic(dir_ / "heights.csv", "new");

  EXPECT_FALSE(fs::exists(dead_file));
  EXPECT_FALSE(fs::exists(dead_folder));
  EXPECT_FALSE(fs::exists(dead_other_name));  // beside the target, for another name
  EXPECT_TRUE(fs::exists(dead_but_fresh));    // could be a writer this machine cannot see
  EXPECT_TRUE(fs::exists(live_old));
  EXPECT_TRUE(fs::exists(mine));
  for (const fs::path& p : users) EXPECT_TRUE(fs::exists(p)) << p;
  EXPECT_EQ(slurp(dir_ / "heights.csv"), "new");
  ::kill(live, SIGKILL);
  ::waitpid(live, nullptr, 0);
}

TEST_F(AtomicFile, MissingFolderIsNamed) {
  EXPECT_EQ(errorOf([&] { writeFileAtomic(dir_ / "nodir" / "g.csv", "x"); }),
            (dir_ / "nodir" / "g.csv").string() + ": folder " + (dir_ / "nodir").string() + " does not exist");
}

}  // namespace
}  // namespace fslab

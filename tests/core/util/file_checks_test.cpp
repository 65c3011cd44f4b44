// Inputs that are not regular files are refused before they are opened (a FIFO would
// block the read forever, /dev/zero never ends), and the output rules: absent or a
// regular file in a writable folder, never a symlink, device, FIFO or folder. ctest's
// timeout turns a read that blocks into a failure.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/file_checks.h"
#include "core/util/sha256.h"
#include "tests/support/input_error.h"
#include "tests/support/files.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;
using fslab::testing::errorOf;
using ::testing::HasSubstr;

class FileChecks : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fslab::testing::freshTempDir("fslab-file-checks");
    std::ofstream(dir_ / "file.txt") << "abc";
    fs::create_symlink(dir_ / "file.txt", dir_ / "link.txt");
    ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
};

TEST_F(FileChecks, RegularFilesAndSymlinksToThemAreInputs) {
  EXPECT_NO_THROW(requireRegularFile(dir_ / "file.txt"));
  EXPECT_NO_THROW(requireRegularFile(dir_ / "link.txt"));
  EXPECT_EQ(readFile(dir_ / "link.txt"), "abc");
  EXPECT_EQ(sha256File(dir_ / "link.txt"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST_F(FileChecks, FifoIsRefusedBeforeItIsOpened) {
  const std::string fifo = (dir_ / "fifo").string();
  EXPECT_EQ(errorOf([&] { requireRegularFile(fifo); }), fifo + ": is a FIFO, not a regular file");
  EXPECT_EQ(errorOf([&] { readFile(fifo); }), fifo + ": is a FIFO, not a regular file");
  EXPECT_EQ(errorOf([&] { sha256File(fifo); }), fifo + ": is a FIFO, not a regular file");
  // A symlink to a FIFO is what it points to.
  fs::create_symlink(fifo, dir_ / "fifo-link");
  EXPECT_THAT(errorOf([&] { readFile(dir_ / "fifo-link"); }), HasSubstr("is a FIFO"));
}

TEST_F(FileChecks, DevicesFoldersAndMissingFilesAreRefused) {
  EXPECT_EQ(errorOf([] { sha256File("/dev/zero"); }), "/dev/zero: is a device, not a regular file");
  EXPECT_EQ(errorOf([] { readFile("/dev/zero"); }), "/dev/zero: is a device, not a regular file");
  EXPECT_EQ(errorOf([&] { readFile(dir_); }), dir_.string() + ": is a folder, not a regular file");
  EXPECT_EQ(errorOf([&] { readFile(dir_ / "none"); }), (dir_ / "none").string() + ": cannot open: no such file");
  fs::create_symlink(dir_ / "none", dir_ / "dangling");
  EXPECT_THAT(errorOf([&] { sha256File(dir_ / "dangling"); }), HasSubstr("no such file"));
}

TEST_F(FileChecks, ReadsFilesLargerThanOneChunk) {
  const std::string big(200000, 'x');
  std::ofstream(dir_ / "big.bin", std::ios::binary) << big;
  EXPECT_EQ(readFile(dir_ / "big.bin"), big);
}

TEST_F(FileChecks, OutputMayBeANewNameOrARegularFile) {
  EXPECT_EQ(outputPathProblem(dir_ / "new.csv"), "");
  EXPECT_EQ(outputPathProblem(dir_ / "file.txt"), "");
  EXPECT_EQ(outputPathProblem("relative-new-name.csv"), "");  // in the current folder
}

TEST_F(FileChecks, OutputIsNeverASymlinkDeviceFifoOrFolder) {
  const std::string tail = "; an output must be a regular file or a new name";
  EXPECT_EQ(outputPathProblem(dir_ / "link.txt"), "is a symlink" + tail);
  EXPECT_EQ(outputPathProblem(dir_ / "fifo"), "is a FIFO" + tail);
  EXPECT_EQ(outputPathProblem("/dev/full"), "is a device" + tail);  // only looked at
  EXPECT_EQ(outputPathProblem(dir_), "is a folder" + tail);
  EXPECT_EQ(outputPathProblem(dir_ / "sub/"), "names a folder" + tail);
  EXPECT_EQ(outputPathProblem(""), "empty path");
}

TEST_F(FileChecks, OutputNeedsAnExistingWritableFolder) {
  EXPECT_EQ(outputPathProblem(dir_ / "nodir" / "g.csv"), "folder " + (dir_ / "nodir").string() + " does not exist");
  EXPECT_EQ(outputPathProblem(dir_ / "file.txt" / "g.csv"), (dir_ / "file.txt").string() + " is not a folder");
  fs::create_directories(dir_ / "ro");
  fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  if (::geteuid() == 0) GTEST_SKIP() << "root may write into any folder";
  EXPECT_EQ(outputPathProblem(dir_ / "ro" / "g.csv"), "folder " + (dir_ / "ro").string() + " is not writable");
}

TEST_F(FileChecks, OutputFolderIsAFolderOrANewNameNeverASymlink) {
  fs::create_directories(dir_ / "scene");
  fs::create_directory_symlink(dir_ / "scene", dir_ / "scene-link");
  EXPECT_EQ(outputFolderProblem(dir_ / "scene"), "");
  EXPECT_EQ(outputFolderProblem(dir_ / "scene/"), "");
  EXPECT_EQ(outputFolderProblem(dir_ / "new" / "deeper"), "");  // made with its parents
  const std::string tail = "; an output folder must be a folder or a new name";
  EXPECT_EQ(outputFolderProblem(dir_ / "scene-link"), "is a symlink" + tail);
  EXPECT_EQ(outputFolderProblem(dir_ / "scene-link/"), "is a symlink" + tail);  // the slash does not follow it
  EXPECT_EQ(outputFolderProblem(dir_ / "file.txt"), "is a regular file" + tail);
  EXPECT_EQ(outputFolderProblem(dir_ / "file.txt" / "sub"), (dir_ / "file.txt").string() + " is not a folder");
}

}  // namespace
}  // namespace fslab

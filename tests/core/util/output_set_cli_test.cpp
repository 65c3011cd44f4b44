// The command line's output and input rules (docs/formats.md, "Command line") through
// every subcommand of the built fslab-cli, on a `fslab-cli synth --scene floor` folder:
// an output is a regular file written by rename (a symlink, device, FIFO or folder is
// refused, exit 2, and left as it was); outputs are checked before anything is read and
// written only when the run succeeds; an output is never an input; an input that is not
// a regular file is refused before it is read (each command runs under `timeout`, so a
// read that blocks fails the test instead of hanging it); temporaries of dead writers go.
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/files.h"

namespace {

namespace fs = std::filesystem;
using fslab::testing::slurp;
using ::testing::HasSubstr;
using ::testing::Not;

struct CliRun {
  int code;
  std::string err;
};

// Entries of `dir` that are fslab temporaries.
std::vector<std::string> temporariesIn(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".fslab-tmp.") != std::string::npos) found.push_back(e.path().string());
  return found;
}

class CliOutputs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fslab::testing::freshTempDir("fslab-cli-outputs");
    const CliRun r = run("synth --scene floor --supersample 1 --out " + F().string());
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void SetUp() override {
    work_ = dir_ / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(work_);
  }

  static CliRun run(const std::string& args) {
    const fs::path err = dir_ / "stderr.txt";
    const std::string cmd = "timeout 120 " + std::string(FSLAB_CLI) + " " + args + " 2>" + err.string() + " >/dev/null";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(err)};
  }
  static fs::path F() { return dir_ / "F"; }
  static std::string floorInputs() {
    return "floor --rig " + (F() / "rig.json").string() + " --left " + (F() / "left.png").string() + " --right " +
           (F() / "right.png").string();
  }
  static std::string poseInputs() {
    return "pose --rig " + (F() / "rig.json").string() + " --landmarks " + (F() / "landmarks.json").string() +
           " --observations " + (F() / "observations.json").string();
  }
  static std::string objectsInputs() {
    const std::string l = (F() / "left.png").string(), r = (F() / "right.png").string();
    return "objects --rig " + (F() / "rig.json").string() + " --left " + l + " --right " + r +
           " --background-left " + l + " --background-right " + r;
  }
  // Commands that write one file with --out, up to the option.
  static std::vector<std::string> fileCommands() {
    return {floorInputs(), poseInputs(), objectsInputs(), "convert --in " + (F() / "rig.json").string(),
            "calibrate --model equidistant --points-left /nonexistent/l.xml --object-points /nonexistent/o.xml "
            "--image-size 640x480"};
  }
  static inline fs::path dir_;
  fs::path work_;
};

TEST_F(CliOutputs, SymlinkFifoFolderOrDeviceAsOutputIsRefusedAndLeftAsItWas) {
  std::ofstream(work_ / "precious.json") << "keep";
  fs::create_symlink(work_ / "precious.json", work_ / "link.json");
  ASSERT_EQ(::mkfifo((work_ / "fifo.json").c_str(), 0600), 0);
  fs::create_directories(work_ / "folder.json");
  std::vector<std::pair<fs::path, std::string>> targets{
      {work_ / "link.json", "is a symlink"}, {work_ / "fifo.json", "is a FIFO"}, {work_ / "folder.json", "is a folder"}};
  // A device node of our own, as /dev/full (1, 7); never the real one.
  if (::mknod((work_ / "full.json").c_str(), S_IFCHR | 0600, makedev(1, 7)) == 0) {
    targets.push_back({work_ / "full.json", "is a device"});
  } else {
    std::cerr << "not root: no device node to test with\n";
  }
  for (const std::string& cmd : fileCommands()) {
    for (const auto& [target, kind] : targets) {
      const CliRun r = run(cmd + " --out " + target.string());
      EXPECT_EQ(r.code, 2) << cmd << " --out " << target << "\n" << r.err;
      EXPECT_THAT(r.err, HasSubstr("--out " + target.string() + ": " + kind)) << cmd;
    }
  }
  EXPECT_TRUE(fs::is_symlink(work_ / "link.json"));
  EXPECT_EQ(slurp(work_ / "precious.json"), "keep");
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(work_ / "fifo.json")));
  EXPECT_TRUE(fs::is_empty(work_ / "folder.json"));
  if (targets.size() == 4) {
    EXPECT_TRUE(fs::is_character_file(fs::symlink_status(work_ / "full.json")));
  }
  // --report, --rig-out and the images follow the same rule.
  for (const std::string opt : {"--report", "--rig-out", "--grid-out", "--disparity"}) {
    const CliRun r = run(floorInputs() + " --out " + (work_ / "h.csv").string() + " " + opt + " " +
                         (work_ / "link.json").string());
    EXPECT_EQ(r.code, 2) << opt << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(opt + " " + (work_ / "link.json").string() + ": is a symlink"));
  }
  EXPECT_FALSE(fs::exists(work_ / "h.csv"));
  EXPECT_EQ(slurp(work_ / "precious.json"), "keep");
}

TEST_F(CliOutputs, OutputFolderThatIsASymlinkOrAFileIsRefused) {
  fs::create_directories(work_ / "real");
  fs::create_directory_symlink(work_ / "real", work_ / "link");
  std::ofstream(work_ / "file") << "keep";
  for (const std::string cmd : {"synth --scene floor --supersample 1", "record --source synthetic:floor --frames 1"}) {
    CliRun r = run(cmd + " --out " + (work_ / "link").string());
    EXPECT_EQ(r.code, 2) << cmd << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr("--out " + (work_ / "link").string() + ": is a symlink")) << cmd;
    r = run(cmd + " --out " + (work_ / "file").string());
    EXPECT_EQ(r.code, 2) << cmd << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr("--out " + (work_ / "file").string() + ": is a regular file")) << cmd;
  }
  EXPECT_TRUE(fs::is_empty(work_ / "real"));
  EXPECT_EQ(slurp(work_ / "file"), "keep");
}

TEST_F(CliOutputs, RunThatFailsLeavesNoOutputs) {
  const fs::path h = work_ / "h.csv";
  const std::string nodir = (work_ / "nodir").string();
  for (const std::string opt : {"--grid-out", "--report", "--rig-out", "--disparity"}) {
    const CliRun r = run(floorInputs() + " --out " + h.string() + " " + opt + " " + nodir + "/x");
    EXPECT_EQ(r.code, 2) << opt << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(opt + " " + nodir + "/x: folder " + nodir + " does not exist"));
    EXPECT_FALSE(fs::exists(h)) << opt;
  }
  CliRun r = run(poseInputs() + " --out " + (work_ / "r.json").string() + " --report " + nodir + "/r.json");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(work_ / "r.json"));
  r = run(objectsInputs() + " --out " + (work_ / "o.csv").string() + " --points-out " + nodir + "/p.ply");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(work_ / "o.csv"));
  // A write that fails after others were staged (no image writer for the extension):
  // the staged heights are removed with it.
  r = run(floorInputs() + " --out " + h.string() + " --report " + (work_ / "r.json").string() + " --disparity " +
          (work_ / "d.nosuchformat").string());
  EXPECT_NE(r.code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr((work_ / "d.nosuchformat").string()));
  EXPECT_THAT(r.err, Not(HasSubstr(".fslab-tmp.")));
  EXPECT_FALSE(fs::exists(h));
  EXPECT_FALSE(fs::exists(work_ / "r.json"));
  EXPECT_THAT(temporariesIn(work_), ::testing::IsEmpty());
}

TEST_F(CliOutputs, SuccessfulRunWritesEveryOutputAndNoTemporaries) {
  const CliRun r = run(floorInputs() + " --out " + (work_ / "h.csv").string() + " --grid-out " +
                       (work_ / "g.csv").string() + " --rig-out " + (work_ / "rig.json").string() + " --disparity " +
                       (work_ / "d.png").string() + " --report " + (work_ / "r.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"h.csv", "g.csv", "rig.json", "d.png", "r.json"})
    EXPECT_GT(fs::file_size(work_ / name), 0u) << name;
  EXPECT_THAT(slurp(work_ / "h.csv"), ::testing::StartsWith("u,v,valid,disparity,X,Y,Z,height_approx,sigma\n"));
  EXPECT_THAT(temporariesIn(work_), ::testing::IsEmpty());
}

TEST_F(CliOutputs, InputThatIsNotARegularFileIsRefusedBeforeItIsRead) {
  const fs::path fifo = work_ / "fifo.png";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string rig = (F() / "rig.json").string(), right = (F() / "right.png").string();
  const std::string out = " --out " + (work_ / "h.csv").string();
  CliRun r = run("floor --rig " + rig + " --left /dev/zero --right " + right + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("/dev/zero: is a device, not a regular file"));
  r = run("floor --rig " + rig + " --left " + fifo.string() + " --right " + right + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(fifo.string() + ": is a FIFO, not a regular file"));
  r = run("floor --rig " + fifo.string() + " --left " + right + " --right " + right + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(fifo.string() + ": is a FIFO"));
  r = run(objectsInputs() + " --background-mixed /dev/zero" + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("/dev/zero: is a device"));

  // A rig whose mask is a FIFO.
  const fs::path G = work_ / "G";
  fs::copy(F(), G);
  fs::remove(G / "left-mask.png");
  ASSERT_EQ(::mkfifo((G / "left-mask.png").c_str(), 0600), 0);
  r = run("floor --rig " + (G / "rig.json").string() + " --left " + right + " --right " + right + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr((G / "left-mask.png").string() + "' is a FIFO, not a regular file"));

  // A recording whose image is a FIFO.
  const fs::path rec = work_ / "rec";
  fs::create_directories(rec / "left");
  fs::copy_file(F() / "right.png", rec / "right.png");
  ASSERT_EQ(::mkfifo((rec / "left" / "000000.png").c_str(), 0600), 0);
  std::ofstream(rec / "frames.csv") << "index,t_left_ns,t_right_ns,left,right\n0,0,0,left/000000.png,right.png\n";
  r = run("floor --rig " + rig + " --recording " + rec.string() + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("000000.png: is a FIFO"));

  // JSON, OpenCV FileStorage and OCamCalib readers.
  for (const char* name : {"obs.json", "points.xml", "calib.txt", "cam.yaml"}) ASSERT_EQ(::mkfifo((work_ / name).c_str(), 0600), 0);
  r = run("pose --rig " + rig + " --landmarks " + (F() / "landmarks.json").string() + " --observations " +
          (work_ / "obs.json").string() + " --out " + (work_ / "r.json").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("obs.json: is a FIFO"));
  r = run("calibrate --model equidistant --points-left " + (work_ / "points.xml").string() + " --object-points " +
          (work_ / "points.xml").string() + " --image-size 640x480 --out " + (work_ / "c.json").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("points.xml: is a FIFO"));
  for (const char* name : {"points.xml", "calib.txt", "cam.yaml"}) {
    r = run("convert --in " + (work_ / name).string() + " --out " + (work_ / "c.json").string());
    EXPECT_EQ(r.code, 2) << name << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(std::string(name) + ": is a FIFO")) << name;
  }
  EXPECT_FALSE(fs::exists(work_ / "h.csv"));
}

TEST_F(CliOutputs, OutputThatIsAnInputIsRefused) {
  const fs::path rig = work_ / "r.json";
  fs::copy_file(F() / "rig.json", rig);
  const std::string before = slurp(rig);
  const std::string pair = " --left " + (F() / "left.png").string() + " --right " + (F() / "right.png").string();
  for (const std::string& out : {rig.string(), (work_ / "." / "r.json").string()}) {
    const CliRun r = run("floor --rig " + rig.string() + pair + " --out " + out);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr("--out " + out + ": is the input " + rig.string()));
  }
  fs::create_hard_link(rig, work_ / "hard.json");
  CliRun r = run("floor --rig " + rig.string() + pair + " --out " + (work_ / "h.csv").string() + " --rig-out " +
                 (work_ / "hard.json").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--rig-out " + (work_ / "hard.json").string() + ": is the input"));
  r = run("convert --in " + rig.string() + " --out " + rig.string());
  EXPECT_EQ(r.code, 2) << r.err;
  r = run(poseInputs() + " --out " + (F() / "landmarks.json").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("is the input"));
  EXPECT_EQ(slurp(rig), before);
  EXPECT_FALSE(fs::exists(work_ / "h.csv"));
}

TEST_F(CliOutputs, EmptyOrSharedOutputPathIsRefusedBeforeAnythingIsRead) {
  const std::string missing = "floor --rig /nonexistent/rig.json --left /nonexistent/l.png --right /nonexistent/r.png";
  CliRun r = run(missing + " --out ''");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--out"));
  EXPECT_THAT(r.err, HasSubstr("an output path may not be empty"));
  EXPECT_THAT(r.err, Not(HasSubstr("/nonexistent")));
  r = run(missing + " --out " + (work_ / "h.csv").string() + " --report ''");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--report"));
  EXPECT_THAT(r.err, Not(HasSubstr("/nonexistent")));
  r = run(missing + " --out " + (work_ / "x.csv").string() + " --grid-out " + (work_ / "." / "x.csv").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("is also --out's path"));
  r = run(missing + " --out " + (work_ / "nodir" / "h.csv").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("does not exist"));
  EXPECT_THAT(r.err, Not(HasSubstr("/nonexistent")));
}

TEST_F(CliOutputs, NextRunRemovesTemporariesOfKilledRunsAndKeepsLiveOnes) {
  const auto old = fs::file_time_type::clock::now() - std::chrono::minutes(5);
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const pid_t live = ::fork();
  if (live == 0) {
    ::pause();
    ::_exit(0);
  }
  const fs::path stale = work_ / (".c.json.fslab-tmp." + std::to_string(dead) + ".0123456789abcdef.json");
  const fs::path kept = work_ / (".c.json.fslab-tmp." + std::to_string(live) + ".0123456789abcdef.json");
  for (const fs::path& p : {stale, kept}) {
    std::ofstream(p) << std::string(100000, 'x');
    fs::last_write_time(p, old);
  }
  const CliRun r = run("convert --in " + (F() / "rig.json").string() + " --out " + (work_ / "c.json").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(kept));
  EXPECT_TRUE(fs::exists(work_ / "c.json"));
  ::kill(live, SIGKILL);
  ::waitpid(live, nullptr, 0);
}

TEST_F(CliOutputs, SynthFillsAnExistingFolderAndKeepsItsOtherFiles) {
  fs::create_directories(work_ / "scene");
  std::ofstream(work_ / "scene" / "notes.txt") << "mine";
  const CliRun r = run("synth --scene floor --supersample 1 --out " + (work_ / "scene").string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"notes.txt", "left.png", "right.png", "rig.json", "truth.json"})
    EXPECT_TRUE(fs::exists(work_ / "scene" / name)) << name;
  EXPECT_EQ(slurp(work_ / "scene" / "notes.txt"), "mine");
  EXPECT_THAT(temporariesIn(work_), ::testing::IsEmpty());
  EXPECT_THAT(temporariesIn(work_ / "scene"), ::testing::IsEmpty());
}

}  // namespace

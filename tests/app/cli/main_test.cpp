// fslab-cli's entry point: a misspelt subcommand is named with the list of subcommands
// (CLI11 alone said "A subcommand is required"), exit 2 as for any bad argument; --quiet
// and --verbose choose what goes to stderr (docs/formats.md, "Command line").
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

struct CliRun {
  int code;
  std::string err;
};

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "cli_main_test_" + std::to_string(::getpid()) + "_" + name;
}

CliRun run(const std::string& args) {
  const std::string err = tempPath("stderr.txt");
  const int status = std::system((std::string(FSLAB_CLI) + " " + args + " >/dev/null 2>" + err).c_str());
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str()};
}

TEST(CliMain, AnUnknownSubcommandIsNamedWithTheSubcommands) {
  const CliRun r = run("flor --rig r.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "error: unknown subcommand 'flor'; the subcommands are calibrate, cameras, convert, floor, map, objects, "
            "pose, record, synth (fslab-cli --help)\n");
}

TEST(CliMain, KnownSubcommandsAndOptionsStillParse) {
  EXPECT_EQ(run("--version").code, 0);
  EXPECT_EQ(run("--help").code, 0);
  const CliRun missing = run("floor");  // a known subcommand without its required options
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("--rig is required"), std::string::npos) << missing.err;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A stereo calibration from OpenCV's point files: a run with progress, fits and a report.
std::string calibrateArgs(const std::string& out) {
  const std::string jy = std::string(FSLAB_TEST_DATA_DIR) + "/calib/opencv_fisheye_calib3_stereo_from_JY/";
  return "calibrate --model kannala_brandt --points-left " + jy + "left.xml --points-right " + jy +
         "right.xml --object-points " + jy + "object.xml --image-size 1280x800 --out " + out + ".json --report " +
         out + ".report.json";
}

TEST(CliMain, QuietKeepsOnlyWarningsAndVerboseAddsStagesAndParameters) {
  const CliRun normal = run(calibrateArgs(tempPath("normal")));
  ASSERT_EQ(normal.code, 0) << normal.err;
  // Into a file the progress is whole lines, no carriage returns.
  EXPECT_EQ(normal.err.find('\r'), std::string::npos) << normal.err;
  EXPECT_NE(normal.err.find("calibrate: stereo rms "), std::string::npos) << normal.err;
  EXPECT_NE(normal.err.find("calibrate: left kannala_brandt fx "), std::string::npos) << normal.err;
  EXPECT_EQ(normal.err.find("calibrate: timings"), std::string::npos) << normal.err;

  const CliRun quiet = run("--quiet " + calibrateArgs(tempPath("quiet")));
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  // Only warning-like lines are left: every line the default printed that is not one is gone.
  std::istringstream lines(quiet.err);
  for (std::string line; std::getline(lines, line);) {
    const bool warning_like = line.find("warning") != std::string::npos || line.find("outlier") != std::string::npos;
    EXPECT_TRUE(warning_like) << "--quiet printed: " << line;
  }
  const CliRun verbose = run(calibrateArgs(tempPath("verbose")) + " --verbose");  // after the subcommand too
  ASSERT_EQ(verbose.code, 0) << verbose.err;
  EXPECT_NE(verbose.err.find("calibrate: stereo rms "), std::string::npos) << verbose.err;
  EXPECT_NE(verbose.err.find("calibrate: parameters {"), std::string::npos) << verbose.err;
  EXPECT_NE(verbose.err.find("calibrate: timings "), std::string::npos) << verbose.err;
  EXPECT_NE(verbose.err.find(" total "), std::string::npos) << verbose.err;

  // The outputs do not depend on the verbosity (the report's time stamps and timings aside).
  EXPECT_EQ(slurp(tempPath("normal.json")), slurp(tempPath("quiet.json")));
  EXPECT_EQ(slurp(tempPath("normal.json")), slurp(tempPath("verbose.json")));

  const CliRun both = run("--quiet --verbose " + calibrateArgs(tempPath("both")));
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.err.find("excludes"), std::string::npos) << both.err;
}

}  // namespace

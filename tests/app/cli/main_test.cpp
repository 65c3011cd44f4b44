// fslab-cli's entry point: a misspelt subcommand is named with the list of subcommands
// (CLI11 alone said "A subcommand is required"), exit 2 as for any bad argument.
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

CliRun run(const std::string& args) {
  const std::string err = ::testing::TempDir() + "cli_main_test_" + std::to_string(::getpid()) + ".txt";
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
            "error: unknown subcommand 'flor'; the subcommands are calibrate, cameras, convert, floor, objects, "
            "pose, record, synth (fslab-cli --help)\n");
}

TEST(CliMain, KnownSubcommandsAndOptionsStillParse) {
  EXPECT_EQ(run("--version").code, 0);
  EXPECT_EQ(run("--help").code, 0);
  const CliRun missing = run("floor");  // a known subcommand without its required options
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("--rig is required"), std::string::npos) << missing.err;
}

}  // namespace

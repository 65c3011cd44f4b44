// OutputSet: outputs checked when declared, staged beside their targets, renamed only by
// commit; a run that fails leaves neither outputs nor temporary files; an output is never
// an input, never another output's path.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/util/error.h"
#include "core/util/output_set.h"
#include "tests/support/files.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;
using fslab::testing::slurp;
using fslab::testing::namesIn;
using ::testing::HasSubstr;
using ::testing::Not;

class OutputSetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fslab::testing::freshTempDir("fslab-output-set");
    std::ofstream(dir_ / "rig.json") << "input";
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The InputError message of declaring `outputs` with dir_/rig.json as the input.
  std::string declareError(std::vector<OutputSet::Output> outputs) {
    try {
      OutputSet set(std::move(outputs), {dir_ / "rig.json"});
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(OutputSetTest, NothingAppearsUntilCommitThenEverything) {
  const fs::path a = dir_ / "h.csv", b = dir_ / "g.csv";
  OutputSet set({{"--out", a}, {"--grid-out", b}, {"--report", ""}}, {dir_ / "rig.json"});
  EXPECT_TRUE(set.wanted("--out"));
  EXPECT_FALSE(set.wanted("--report"));
  set.write("--out", "heights");
  EXPECT_FALSE(fs::exists(a));
  EXPECT_EQ(namesIn(dir_).size(), 2u);  // rig.json and the staged heights
  set.write("--grid-out", [](const fs::path& tmp) {
    EXPECT_EQ(tmp.extension(), ".csv");
    std::ofstream(tmp) << "grid";
  });
  set.write("--report", "never written: not asked for");
  EXPECT_FALSE(fs::exists(b));
  set.commit();
  EXPECT_EQ(slurp(a), "heights");
  EXPECT_EQ(slurp(b), "grid");
  EXPECT_EQ(namesIn(dir_), (std::set<std::string>{"g.csv", "h.csv", "rig.json"}));
}

TEST_F(OutputSetTest, FailedRunLeavesPreviousOutputsAndNoTemporaries) {
  const fs::path a = dir_ / "h.csv", b = dir_ / "g.csv";
  std::ofstream(a) << "previous";
  try {
    OutputSet set({{"--out", a}, {"--grid-out", b}}, {});
    set.write("--out", "new heights");
    set.write("--grid-out", [](const fs::path& tmp) {
      std::ofstream(tmp) << "half a grid";
      throw std::runtime_error("out of memory");
    });
    FAIL() << "the grid's write threw";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "out of memory");
  }
  EXPECT_EQ(slurp(a), "previous");
  EXPECT_FALSE(fs::exists(b));
  EXPECT_EQ(namesIn(dir_), (std::set<std::string>{"h.csv", "rig.json"}));
}

TEST_F(OutputSetTest, SetDestroyedBeforeCommitRemovesItsTemporaries) {
  {
    OutputSet set({{"--out", dir_ / "h.csv"}, {"--scene", dir_ / "scene", true}}, {});
    set.write("--out", "x");
    set.write("--scene", [](const fs::path& tmp) { std::ofstream(tmp / "left.png") << "png"; });
  }
  EXPECT_EQ(namesIn(dir_), std::set<std::string>{"rig.json"});
}

TEST_F(OutputSetTest, WriterMessagesNameTheTargetNotTheTemporary) {
  OutputSet set({{"--disparity", dir_ / "d.png"}}, {});
  try {
    set.write("--disparity", [](const fs::path& tmp) { throw InputError(tmp.string() + ": cannot write image"); });
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir_ / "d.png").string() + ": cannot write image");
  }
}

// One writer for several outputs (a raster's PNG and YAML): a temporary each, beside its
// own target; a failure removes them all and names the targets; renamed by commit only.
TEST_F(OutputSetTest, OutputsWrittenTogetherAreStagedTogether) {
  const fs::path png = dir_ / "map.png", yaml = dir_ / "map.yaml";
  {
    OutputSet set({{"--raster", png}, {"--raster's YAML", yaml}}, {});
    try {
      set.write(std::vector<std::string>{"--raster", "--raster's YAML"}, [](const std::vector<fs::path>& tmps) {
        std::ofstream(tmps[0]) << "png";
        throw InputError(tmps[1].string() + ": cannot write, after " + tmps[0].string());
      });
      FAIL();
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), yaml.string() + ": cannot write, after " + png.string());
    }
    EXPECT_EQ(namesIn(dir_), std::set<std::string>{"rig.json"});
    set.write(std::vector<std::string>{"--raster", "--raster's YAML"}, [](const std::vector<fs::path>& tmps) {
      ASSERT_EQ(tmps.size(), 2u);
      EXPECT_EQ(tmps[0].extension(), ".png");
      EXPECT_EQ(tmps[1].extension(), ".yaml");
      std::ofstream(tmps[0]) << "png";
      std::ofstream(tmps[1]) << "yaml";
    });
    EXPECT_FALSE(fs::exists(png));
    EXPECT_FALSE(fs::exists(yaml));
    EXPECT_EQ(set.path("--raster's YAML"), yaml);
    set.commit();
  }
  EXPECT_EQ(slurp(png), "png");
  EXPECT_EQ(slurp(yaml), "yaml");
  // All of them asked for or none: one without the other is a programming error.
  OutputSet part({{"--raster", png}, {"--raster's YAML", ""}}, {});
  EXPECT_THROW(part.write(std::vector<std::string>{"--raster", "--raster's YAML"}, [](const auto&) {}),
               std::logic_error);
  OutputSet none({{"--raster", ""}, {"--raster's YAML", ""}}, {});
  none.write(std::vector<std::string>{"--raster", "--raster's YAML"}, [](const auto&) { FAIL() << "not asked for"; });
  none.commit();
}

TEST_F(OutputSetTest, AnOutputWithoutAnOptionIsNamedByItsPath) {
  fs::create_directories(dir_ / "folder.csv");
  EXPECT_EQ(declareError({{"", dir_ / "folder.csv"}}),
            (dir_ / "folder.csv").string() + ": is a folder; an output must be a regular file or a new name");
}

TEST_F(OutputSetTest, OutputsAreCheckedWhenDeclared) {
  const std::string d = dir_.string();
  EXPECT_EQ(declareError({{"--out", dir_ / "h.csv"}, {"--grid-out", dir_ / "nodir" / "g.csv"}}),
            "--grid-out " + d + "/nodir/g.csv: folder " + d + "/nodir does not exist");
  fs::create_symlink(dir_ / "rig.json", dir_ / "link.json");
  EXPECT_EQ(declareError({{"--rig-out", dir_ / "link.json"}}),
            "--rig-out " + d + "/link.json: is a symlink; an output must be a regular file or a new name");
  EXPECT_EQ(declareError({{"--out", "/dev/full"}}),
            "--out /dev/full: is a device; an output must be a regular file or a new name");
  EXPECT_EQ(declareError({{"--report", dir_}}),
            "--report " + d + ": is a folder; an output must be a regular file or a new name");
  EXPECT_EQ(declareError({{"--scene", dir_ / "rig.json", true}}),
            "--scene " + d + "/rig.json: is a regular file; an output folder must be a folder or a new name");
  EXPECT_EQ(declareError({{"--out", dir_ / "h.csv"}, {"--grid-out", dir_ / "g.csv"}}), "");
}

TEST_F(OutputSetTest, AnOutputIsNeverAnInput) {
  const std::string d = dir_.string();
  const std::string tail = ": is the input " + d + "/rig.json; an output never replaces an input";
  EXPECT_EQ(declareError({{"--out", dir_ / "rig.json"}}), "--out " + d + "/rig.json" + tail);
  EXPECT_EQ(declareError({{"--out", dir_ / "." / "rig.json"}}), "--out " + d + "/./rig.json" + tail);
  fs::create_directories(dir_ / "sub");
  EXPECT_EQ(declareError({{"--out", dir_ / "sub" / ".." / "rig.json"}}), "--out " + d + "/sub/../rig.json" + tail);
  fs::create_hard_link(dir_ / "rig.json", dir_ / "hard.json");
  EXPECT_EQ(declareError({{"--out", dir_ / "hard.json"}}), "--out " + d + "/hard.json" + tail);
  // An input given through a symlink is the file it points to.
  fs::create_symlink(dir_ / "other.json", dir_ / "to-other.json");
  std::ofstream(dir_ / "other.json") << "x";
  try {
    OutputSet set({{"--out", dir_ / "other.json"}}, {dir_ / "to-other.json"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is the input " + d + "/to-other.json"));
  }
  EXPECT_EQ(slurp(dir_ / "rig.json"), "input");
}

TEST_F(OutputSetTest, TwoOutputsNeverShareAPath) {
  const std::string d = dir_.string();
  fs::create_directories(dir_ / "sub");
  EXPECT_EQ(declareError({{"--out", dir_ / "x.csv"}, {"--grid-out", dir_ / "sub" / ".." / "x.csv"}}),
            "--grid-out " + d + "/sub/../x.csv: is also --out's path; each output needs a path of its own");
}

TEST_F(OutputSetTest, OutputAskedForButNeverWrittenIsAnError) {
  OutputSet set({{"--out", dir_ / "h.csv"}, {"--grid-out", dir_ / "g.csv"}}, {});
  set.write("--out", "x");
  EXPECT_THROW(set.commit(), std::logic_error);
  EXPECT_THROW(set.write("--frames-out", "x"), std::logic_error);  // not declared
}

TEST_F(OutputSetTest, TargetThatChangedKindStopsTheCommitBeforeAnyRename) {
  OutputSet set({{"--out", dir_ / "h.csv"}, {"--grid-out", dir_ / "g.csv"}}, {});
  set.write("--out", "x");
  set.write("--grid-out", "y");
  fs::create_symlink(dir_ / "rig.json", dir_ / "g.csv");  // appears during the run
  EXPECT_THROW(set.commit(), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "h.csv"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "g.csv"));
  EXPECT_EQ(slurp(dir_ / "rig.json"), "input");
}

TEST_F(OutputSetTest, FolderOutputIsMadeWithItsParentsOrFilledFileByFile) {
  const fs::path fresh = dir_ / "new" / "scene";
  {
    OutputSet set({{"--out", fresh, true}}, {});
    set.write("--out", [this](const fs::path& tmp) {
      EXPECT_EQ(tmp.parent_path(), dir_);  // staged in the nearest folder that exists
      std::ofstream(tmp / "left.png") << "L";
    });
    EXPECT_FALSE(fs::exists(dir_ / "new"));
    set.commit();
  }
  EXPECT_EQ(namesIn(fresh), std::set<std::string>{"left.png"});

  std::ofstream(fresh / "notes.txt") << "mine";
  std::ofstream(fresh / "left.png") << "old";
  {
    OutputSet set({{"--out", fresh.string() + "/", true}}, {});
    set.write("--out", [](const fs::path& tmp) {
      std::ofstream(tmp / "left.png") << "L2";
      std::ofstream(tmp / "rig.json") << "R";
    });
    set.commit();
  }
  EXPECT_EQ(namesIn(fresh), (std::set<std::string>{"left.png", "notes.txt", "rig.json"}));
  EXPECT_EQ(slurp(fresh / "left.png"), "L2");
  EXPECT_EQ(namesIn(dir_), (std::set<std::string>{"new", "rig.json"}));
  EXPECT_EQ(namesIn(dir_ / "new"), std::set<std::string>{"scene"});
}

}  // namespace
}  // namespace fslab

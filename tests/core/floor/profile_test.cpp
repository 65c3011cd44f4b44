// Height profiles along a section (the floor-plane rectification paper, Figs. 11, 12): exact values on a box of known
// height (truth function, a grid filled from it, hand-made samples), and the measured
// profile of the built-in floor scene against its truth within the accuracy that
// floor_pipeline_test asserts for the pipeline (top median 2 mm, p90 5 mm; floor p90
// 2 mm; points within 2 cm of an edge left out).
#include "core/floor/profile.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "core/floor/floor_pipeline.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "core/util/error.h"

namespace fslab {
namespace {

// One box on the floor: 0.4 m along X (its width axis at yaw 0), 0.2 m along Z, 0.1 m high.
Scene boxScene(double yaw_deg = 0) {
  Scene s;
  s.boxes = {{0.0, 0.0, 0.4, 0.2, 0.1, yaw_deg, "box"}};
  return s;
}

std::function<double(double, double)> truthOf(const Scene& s) {
  return [&s](double x, double z) { return s.heightAt(x, z); };
}

// A grid laid out as buildHeightGrid lays it (width axis (-cos t, sin t), length axis
// (sin t, cos t)), each cell holding the truth at its centre.
HeightGrid gridOfTruth(const Scene& s, const Eigen::Vector2d& center, double width, double length,
                       double direction_deg, double cell) {
  const double t = direction_deg * M_PI / 180;
  const Eigen::Vector2d l(std::sin(t), std::cos(t)), w(-std::cos(t), std::sin(t));
  HeightGrid g;
  g.cell = cell;
  g.cols = static_cast<int>(std::ceil(width / cell - 1e-9));
  g.rows = static_cast<int>(std::ceil(length / cell - 1e-9));
  const Eigen::Vector2d corner = center - 0.5 * width * w - 0.5 * length * l;
  for (int j = 0; j < g.rows; ++j)
    for (int i = 0; i < g.cols; ++i) {
      HeightCell c;
      c.center_xz = corner + (i + 0.5) * cell * w + (j + 0.5) * cell * l;
      c.count = 1;
      c.mean = c.min = c.max = s.heightAt(c.center_xz.x(), c.center_xz.y());
      g.cells.push_back(c);
    }
  return g;
}

TEST(Profile, SectionDistancesEndExactlyAtTheEnd) {
  const auto d = sectionDistances({0, 0}, {0.3, 0.4}, 0.2);  // length 0.5
  ASSERT_EQ(d.size(), 4u);
  EXPECT_DOUBLE_EQ(d[0], 0.0);
  EXPECT_DOUBLE_EQ(d[2], 0.4);
  EXPECT_DOUBLE_EQ(d[3], 0.5);
  EXPECT_EQ(sectionDistances({1, 1}, {1, 1}, 0.1).size(), 2u);
  EXPECT_THROW(sectionDistances({0, 0}, {1, 0}, 0.0), InputError);
}

TEST(Profile, TruthAcrossABoxStepsAtItsFaces) {
  const Scene s = boxScene();
  // Along X through the box: top from X = -0.2 to 0.2, i.e. distance 0.3 .. 0.7.
  const HeightProfile p = sampleProfile(truthOf(s), {-0.5, 0.0}, {0.5, 0.0}, 0.001);
  ASSERT_EQ(p.size(), 1001u);
  for (size_t i = 0; i < p.size(); ++i) {
    const double d = p.distance[i];
    if (std::abs(d - 0.3) < 1e-6 || std::abs(d - 0.7) < 1e-6) continue;  // on a face
    EXPECT_DOUBLE_EQ(p.height[i], d > 0.3 && d < 0.7 ? 0.1 : 0.0) << "at " << d;
  }
  // Along Z: 0.2 m of top.
  const HeightProfile q = sampleProfile(truthOf(s), {0.0, -0.5}, {0.0, 0.5}, 0.01);
  const auto on_top = std::count(q.height.begin(), q.height.end(), 0.1);
  EXPECT_GE(on_top, 19);  // 0.41 .. 0.59, and the faces at 0.40, 0.60 count as top
  EXPECT_LE(on_top, 21);
}

TEST(Profile, GridProfileIsTheMeanOfTheCellUnderEachPoint) {
  const Scene s = boxScene(0);
  for (double direction : {0.0, 30.0}) {
    SCOPED_TRACE(direction);
    const HeightGrid g = gridOfTruth(s, {0.05, 0.02}, 1.2, 1.0, direction, 0.02);
    const HeightGridFrame f = gridFrame(g);
    for (int k = 0; k < static_cast<int>(g.cells.size()); ++k) ASSERT_EQ(cellIndexAt(g, f, g.cells[k].center_xz), k);
    const auto corners = cellCorners(g, f, 7);
    EXPECT_NEAR(((corners[0] + corners[2]) / 2 - g.cells[7].center_xz).norm(), 0, 1e-12);
    EXPECT_NEAR((corners[1] - corners[0]).norm(), 0.02, 1e-12);
    EXPECT_EQ(cellIndexAt(g, f, {5.0, 5.0}), -1);

    const Eigen::Vector2d a(-0.45, -0.03), b(0.52, 0.04);
    const HeightProfile p = sampleProfile(g, a, b, 0.005);
    const HeightProfile truth = sampleProfile(truthOf(s), a, b, 0.005);
    ASSERT_EQ(p.size(), truth.size());
    int top = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector2d xz = a + p.distance[i] * (b - a).normalized();
      const int k = cellIndexAt(g, f, xz);
      ASSERT_GE(k, 0);
      EXPECT_EQ(p.height[i], g.cells[k].mean);
      // Farther than a cell diagonal from a face, the cell's truth is the point's.
      if (std::abs(std::abs(xz.x()) - 0.2) > 0.03 && std::abs(std::abs(xz.y()) - 0.1) > 0.03) {
        EXPECT_EQ(p.height[i], truth.height[i]) << "at " << p.distance[i];
        top += truth.height[i] == 0.1;
      }
    }
    EXPECT_GT(top, 50);
    // Outside the grid and in empty cells: NaN.
    HeightGrid holes = g;
    for (HeightCell& c : holes.cells) c.count = 0;
    const HeightProfile none = sampleProfile(holes, {-3, 0}, {3, 0}, 0.1);
    EXPECT_TRUE(std::all_of(none.height.begin(), none.height.end(), [](double h) { return std::isnan(h); }));
  }
}

TEST(Profile, SamplesNearTheSectionSortedByDistance) {
  std::vector<FloorSample> samples;
  auto add = [&](double x, double z, double y, double approx, bool valid = true) {
    FloorSample s;
    s.valid = valid;
    s.point = Eigen::Vector3d(x, y, z);
    s.height_approx = approx;
    samples.push_back(s);
  };
  add(0.30, 0.01, 0.10, 0.12);   // in, distance 0.3
  add(0.10, -0.02, 0.00, 0.01);  // in, distance 0.1
  add(0.20, 0.06, 0.05, 0.05);   // too far across
  add(-0.10, 0.00, 0.05, 0.05);  // before a
  add(0.20, 0.00, 0.07, 0.07, false);  // no match
  const HeightProfile m = sampleProfile(samples, {0, 0}, {1, 0}, 0.03, SampleHeight::kMeasured);
  const HeightProfile h = sampleProfile(samples, {0, 0}, {1, 0}, 0.03, SampleHeight::kApprox);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m.distance[0], 0.1);
  EXPECT_DOUBLE_EQ(m.distance[1], 0.3);
  EXPECT_DOUBLE_EQ(m.height[1], 0.10);
  EXPECT_EQ(h.distance, m.distance);
  EXPECT_DOUBLE_EQ(h.height[1], 0.12);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return INFINITY;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

// Within 2 cm of a height discontinuity (floor_pipeline_test's rule).
bool nearEdge(const Scene& scene, double x, double z) {
  const double h = scene.heightAt(x, z);
  for (int k = 0; k < 16; ++k)
    for (double r : {0.01, 0.02})
      if (std::abs(scene.heightAt(x + r * std::cos(k * M_PI / 8), z + r * std::sin(k * M_PI / 8)) - h) > 0.006)
        return true;
  return false;
}

TEST(Profile, MeasuredProfileOfTheFloorSceneMatchesTheTruth) {
  const Scene scene = builtinScene("floor");
  const RenderedScene r = renderScene(scene);
  FloorParams params;
  params.target_area = TargetArea{Eigen::Vector3d(-0.4, 0.0, -1.0), 1.6, 2.0, 0.0};
  FloorPipeline pipeline;
  pipeline.configure(r.rig.left(), r.rig.right(), params);
  const FloorResult result = pipeline.process(r.left, r.right, {.dense = true, .grid = true});
  ASSERT_TRUE(result.grid);

  // Through box-a (15 cm) and the cylinder (12 cm) along Z, and diagonally over the step
  // and the yawed box.
  const std::pair<Eigen::Vector2d, Eigen::Vector2d> sections[] = {
      {{-0.9, -1.95}, {-0.9, -0.05}},
      {{-0.8, -0.3}, {0.3, -1.6}},
  };
  for (const auto& [a, b] : sections) {
    SCOPED_TRACE(testing::Message() << "section " << a.transpose() << " -> " << b.transpose());
    const HeightProfile grid = sampleProfile(*result.grid, a, b, 0.005);
    const HeightProfile truth = sampleProfile(truthOf(scene), a, b, 0.005);
    const Eigen::Vector2d dir = (b - a).normalized();
    std::vector<double> top, floor;
    int with_data = 0;
    for (size_t i = 0; i < grid.size(); ++i) {
      if (std::isnan(grid.height[i])) continue;
      ++with_data;
      const Eigen::Vector2d xz = a + grid.distance[i] * dir;
      if (nearEdge(scene, xz.x(), xz.y())) continue;
      (truth.height[i] > 0.005 ? top : floor).push_back(std::abs(grid.height[i] - truth.height[i]));
    }
    std::printf("grid profile: %d/%zu with data; top median %.2f p90 %.2f mm; floor p90 %.2f mm\n", with_data,
                grid.size(), 1000 * quantile(top, 0.5), 1000 * quantile(top, 0.9), 1000 * quantile(floor, 0.9));
    // The gaps are the floor just beyond each object, hidden from the cameras behind it
    // (~10 cm past box-a, ~15 cm past the cylinder) and its first face.
    EXPECT_GE(with_data, 0.75 * grid.size());
    ASSERT_GT(top.size(), 30u);
    ASSERT_GT(floor.size(), 100u);
    EXPECT_LE(quantile(top, 0.5), 0.002);
    EXPECT_LE(quantile(top, 0.9), 0.005);
    EXPECT_LE(quantile(floor, 0.9), 0.002);

    // The samples within half a sample step of the section, against the truth at their
    // own (X, Z).
    const double half_width = 0.5 * params.sample * result.rect->psize();
    const HeightProfile measured = sampleProfile(result.samples, a, b, half_width, SampleHeight::kMeasured);
    const HeightProfile approx = sampleProfile(result.samples, a, b, half_width, SampleHeight::kApprox);
    ASSERT_EQ(measured.distance, approx.distance);
    ASSERT_GT(measured.size(), 15u);
    std::vector<double> errs;
    for (size_t i = 0; i < measured.size(); ++i) {
      // Off the line by up to half_width: the truth there, not on the line.
      const FloorSample* s = nullptr;
      for (const FloorSample& fs : result.samples)
        if (fs.valid && fs.point.y() == measured.height[i]) s = &fs;
      ASSERT_NE(s, nullptr);
      EXPECT_NEAR((Eigen::Vector2d(s->point.x(), s->point.z()) - a).dot(dir), measured.distance[i], 1e-12);
      if (nearEdge(scene, s->point.x(), s->point.z())) continue;
      errs.push_back(std::abs(measured.height[i] - scene.heightAt(s->point.x(), s->point.z())));
    }
    EXPECT_LE(quantile(errs, 0.9), 0.005);
  }
}

// The profile CSV (docs/formats.md, "Height profile — CSV"): a section from (1, 2) to
// (4, 6) (length 5, direction (0.6, 0.8)), two series, a gap and a point without sigma.
TEST(ProfileCsv, RowsCarryDistanceWorldPointHeightAndSigma) {
  HeightProfile truth{{0.0, 2.5, 5.0}, {0.0, 0.1, NAN}, {}};
  HeightProfile measured{{1.25}, {0.0987654321}, {0.0012345678}};
  const std::string csv = profileCsv({{"truth", truth}, {"current measured", measured}}, {1, 2}, {4, 6});
  EXPECT_EQ(csv,
            "series,distance,X,Z,height,sigma\n"
            "truth,0.000000,1.000000,2.000000,0.000000,\n"
            "truth,2.500000,2.500000,4.000000,0.100000,\n"
            "truth,5.000000,4.000000,6.000000,,\n"
            "current measured,1.250000,1.750000,3.000000,0.098765,0.001235\n");
}

// Almost right: nothing to write, a section without length, a name that would split
// its row. Each is a named failure, and a failed write leaves the old file as it was.
TEST(ProfileCsv, RefusesWhatCannotBeReadBack) {
  const HeightProfile one{{0.5}, {0.01}, {}};
  EXPECT_THROW(profileCsv({}, {0, 0}, {1, 0}), InputError);
  EXPECT_THROW(profileCsv({{"empty", HeightProfile{}}}, {0, 0}, {1, 0}), InputError);
  EXPECT_THROW(profileCsv({{"a", one}}, {1, 1}, {1, 1}), InputError);
  EXPECT_THROW(profileCsv({{"disparity, x 5", one}}, {0, 0}, {1, 0}), InputError);
  EXPECT_THROW(profileCsv({{"a\"b", one}}, {0, 0}, {1, 0}), InputError);

  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "fslab_profile_csv_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / "profile.csv";
  writeProfileCsv(path, {{"a", one}}, {0, 0}, {1, 0});
  const auto read = [&]() {
    std::ifstream in(path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  };
  EXPECT_EQ(read(), "series,distance,X,Z,height,sigma\na,0.500000,0.500000,0.000000,0.010000,\n");
  try {
    writeProfileCsv(path, {}, {0, 0}, {1, 0});
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(read(), "series,distance,X,Z,height,sigma\na,0.500000,0.500000,0.000000,0.010000,\n");
  EXPECT_THROW(writeProfileCsv(dir / "missing" / "p.csv", {{"a", one}}, {0, 0}, {1, 0}), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fslab

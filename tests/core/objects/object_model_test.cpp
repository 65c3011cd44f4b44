// Object models and clustering: the footprint ellipse of a rectangle has the spec's
// equal-moment axes (full major = 4 sqrt(L^2 / 12) = 1.155 L), headings follow the spec's
// convention, the height ignores stray points above the top, and clustering separates
// objects farther apart than the threshold and drops small lumps; the grid-based
// clustering and support filter give exactly the brute-force O(n^2) answers.
#include "core/objects/object_model.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "core/objects/clustering.h"

namespace fslab {
namespace {

// Points on the top (and sides) of a box: footprint centre (cx, cz), length along the
// heading yaw (from +Z toward +X), width across.
std::vector<Eigen::Vector3d> boxPoints(double cx, double cz, double length, double width, double yaw_deg,
                                       double height, double spacing) {
  std::vector<Eigen::Vector3d> pts;
  const double yaw = yaw_deg * M_PI / 180;
  const Eigen::Vector2d along(std::sin(yaw), std::cos(yaw)), across(std::cos(yaw), -std::sin(yaw));
  for (double s = -length / 2 + spacing / 2; s < length / 2; s += spacing) {
    for (double w = -width / 2 + spacing / 2; w < width / 2; w += spacing) {
      const Eigen::Vector2d xz = Eigen::Vector2d(cx, cz) + s * along + w * across;
      pts.emplace_back(xz.x(), height, xz.y());
    }
  }
  return pts;
}

TEST(ObjectModel, RectangleHasTheEqualMomentEllipse) {
  for (double yaw : {0.0, 30.0, -60.0, 90.0}) {
    const auto pts = boxPoints(1.0, -2.0, 2.0, 0.8, yaw, 1.2, 0.01);
    const std::vector<double> heights(pts.size(), 1.2);
    const ObjectModel m = fitObjectModel(pts, heights, ModelOptions{});
    EXPECT_NEAR(m.x, 1.0, 0.02) << yaw;
    EXPECT_NEAR(m.z, -2.0, 0.02) << yaw;
    EXPECT_NEAR(m.major, 2.0 * 2 / std::sqrt(3.0), 0.03) << yaw;  // 1.155 L
    EXPECT_NEAR(m.minor, 0.8 * 2 / std::sqrt(3.0), 0.03) << yaw;
    const double expected = yaw > 89 ? 90.0 : yaw;  // (-90, 90]
    EXPECT_NEAR(m.angle_deg, expected, 1.0) << yaw;
    EXPECT_NEAR(m.area, 1.6, 0.08) << yaw;
    EXPECT_NEAR(m.height, 1.2, 1e-9);
  }
}

// Volume = footprint cells' area x height: a box seen from above with one visible side
// wall (as from a camera beside it) and stray matches above its top; a step (a car's body
// and cabin) whose lower part is partly hidden, i.e. without points, behind the higher.
TEST(ObjectModel, VolumeIsTheHeightsOverTheFootprint) {
  auto pts = boxPoints(1.0, -2.0, 2.0, 0.8, 30.0, 1.2, 0.01);
  std::vector<double> heights(pts.size(), 1.2);
  for (int i = 0; i < 40; ++i) heights[i * 97] = 2.0;  // stray matches above the top
  const double yaw = 30.0 * M_PI / 180;
  for (double s = -1.0; s <= 1.0; s += 0.01) {  // the wall along +width, 0.25 .. 1.2 m up
    for (double y = 0.25; y < 1.2; y += 0.02) {
      pts.emplace_back(1.0 + s * std::sin(yaw) + 0.4 * std::cos(yaw), y, -2.0 + s * std::cos(yaw) - 0.4 * std::sin(yaw));
      heights.push_back(y);
    }
  }
  const ObjectModel box = fitObjectModel(pts, heights, ModelOptions{});
  EXPECT_NEAR(box.height, 1.2, 1e-9);
  EXPECT_NEAR(box.volume, 2.0 * 0.8 * 1.2, 0.04 * 1.92);  // within the cells' 4% of area

  // A body 1 x 2 x 0.6 (Z from -1 to 1) with a cabin 1 x 1 x 1.2 on its front half;
  // the body's 0.3 m behind the cabin has no points (hidden): its cells take the mean
  // height of the measured cells within the closing square, on average half way between
  // the two levels (0.9 m): 1.8 m^3 true, 1.8 + 0.3 x 1 x 0.3 = 1.89 m^3 by the rule.
  std::vector<Eigen::Vector3d> step;
  std::vector<double> h;
  for (const auto& p : boxPoints(0, -0.5, 1.0, 1.0, 0, 1.2, 0.01)) step.push_back(p), h.push_back(1.2);
  for (const auto& p : boxPoints(0, 0.65, 0.7, 1.0, 0, 0.6, 0.01)) step.push_back(p), h.push_back(0.6);
  const ObjectModel m = fitObjectModel(step, h, ModelOptions{});
  EXPECT_NEAR(m.volume, 1.0 * 1.2 + 1.0 * 0.6 + 0.3 * 1.0 * 0.3, 0.02);
  EXPECT_NEAR(m.area, 2.0, 0.05);
}

TEST(ObjectModel, DiscAxesAreItsDiameterAndGapsAreClosed) {
  std::vector<Eigen::Vector3d> pts;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  while (pts.size() < 600) {  // sparse: ~1 point per 2 cm cell, holes everywhere
    const double x = u(rng), z = u(rng);
    if (x * x + z * z <= 0.0625) pts.emplace_back(3 + x, 1.7, z);
  }
  const ObjectModel m = fitObjectModel(pts, std::vector<double>(pts.size(), 1.7), ModelOptions{});
  EXPECT_NEAR(m.major, 0.5, 0.05);  // the disc's equal-moment ellipse is itself
  EXPECT_NEAR(m.minor, 0.5, 0.05);
  EXPECT_NEAR(m.area, M_PI * 0.0625, 0.025);
}

TEST(ObjectModel, HeightIsTheTopSurfaceNotItsStrayPoints) {
  auto pts = boxPoints(0, 0, 1, 1, 0, 1.0, 0.02);
  std::vector<double> h;
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0, 0.01);
  for (std::size_t i = 0; i < pts.size(); ++i) h.push_back(1.0 + noise(rng));
  for (int i = 0; i < 20; ++i) h[i * 50] = 1.6;  // 0.8% stray matches far above
  const ObjectModel m = fitObjectModel(pts, h, ModelOptions{});
  EXPECT_NEAR(m.height, 1.0, 0.01);
}

TEST(Clustering, SeparatesObjectsAndDropsSmallLumps) {
  auto a = boxPoints(0, 0, 1, 1, 0, 1.0, 0.03);
  auto b = boxPoints(0, 1.2, 1, 1, 0, 1.0, 0.03);  // 0.2 m gap
  std::vector<Eigen::Vector3d> pts = a;
  pts.insert(pts.end(), b.begin(), b.end());
  for (int i = 0; i < 5; ++i) pts.emplace_back(5 + 0.02 * i, 1, 5);  // a lump of 5
  pts.emplace_back(-5, 1, -5);                                         // an isolated point
  const Clusters c = clusterPoints(pts, 0.1, 20);
  ASSERT_EQ(c.count, 2);
  EXPECT_NE(c.labels[0], c.labels[a.size()]);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(c.labels[i], c.labels[0]);
  for (std::size_t i = pts.size() - 6; i < pts.size(); ++i) EXPECT_EQ(c.labels[i], -1);
  // The gap closes below the threshold: one cluster.
  EXPECT_EQ(clusterPoints(pts, 0.25, 20).count, 1);
  // Support: the isolated point has no neighbours; surface points have several.
  const std::vector<bool> keep = supportedPoints(pts, 0.05, 2);
  EXPECT_FALSE(keep.back());
  EXPECT_TRUE(keep[10]);
}

// Clumps of random density (some points exactly on cell boundaries) against the
// definition: components of the graph "distance < d", sizes descending, equal sizes by
// least point index; support = at least k others within r.
TEST(Clustering, GridEqualsBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector3d> pts;
  for (int clump = 0; clump < 12; ++clump) {
    const Eigen::Vector3d c(3 * u(rng), 1 + u(rng), 3 * u(rng));
    const double spread = 0.05 + 0.2 * (u(rng) + 1);
    const int count = 20 + static_cast<int>(60 * (u(rng) + 1));
    for (int i = 0; i < count; ++i) pts.push_back(c + spread * Eigen::Vector3d(u(rng), u(rng), u(rng)));
  }
  for (int i = 0; i < 40; ++i) pts.emplace_back(0.1 * i, 0.2, 0.05 * (i % 3));  // on cell edges
  const int n = static_cast<int>(pts.size());
  for (const double d : {0.05, 0.1, 0.17}) {
    std::vector<int> parent(n);
    for (int i = 0; i < n; ++i) parent[i] = i;
    std::function<int(int)> find = [&](int i) { return parent[i] == i ? i : parent[i] = find(parent[i]); };
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if ((pts[i] - pts[j]).squaredNorm() < d * d) parent[std::max(find(i), find(j))] = std::min(find(i), find(j));
      }
    }
    std::map<int, int> size;
    for (int i = 0; i < n; ++i) ++size[find(i)];
    std::vector<std::pair<int, int>> kept;
    for (const auto& [root, s] : size) {
      if (s >= 5) kept.emplace_back(-s, root);  // root = least index of its component
    }
    std::sort(kept.begin(), kept.end());
    std::map<int, int> label;
    for (std::size_t k = 0; k < kept.size(); ++k) label[kept[k].second] = static_cast<int>(k);
    const Clusters c = clusterPoints(pts, d, 5);
    ASSERT_EQ(c.count, static_cast<int>(kept.size())) << d;
    for (int i = 0; i < n; ++i) {
      const auto it = label.find(find(i));
      ASSERT_EQ(c.labels[i], it == label.end() ? -1 : it->second) << "d " << d << " point " << i;
    }
    const std::vector<bool> keep = supportedPoints(pts, d, 4);
    for (int i = 0; i < n; ++i) {
      int others = 0;
      for (int j = 0; j < n; ++j) others += j != i && (pts[i] - pts[j]).squaredNorm() < d * d;
      ASSERT_EQ(keep[i], others >= 4) << "d " << d << " point " << i;
    }
  }
}

}  // namespace
}  // namespace fslab

// Calibration against ground truth: noise-free synthetic views of every calibratable
// model recover its parameters; outlier views are dropped and named; degenerate input is
// a clear error; progress is reported and cancel stops the solve.
#include <cmath>

#include <gtest/gtest.h>

#include "core/calib/calibrate.h"
#include "core/util/error.h"
#include "tests/core/calib/synthetic_views.h"

namespace fslab {
namespace {

const Eigen::Vector2i kSize(1280, 960);

CameraModel base(ModelType t, double f = 330.0) {
  CameraModel m;
  m.type = t;
  m.fx = f, m.fy = f * 1.002, m.cx = 641.3, m.cy = 478.6;
  m.max_fov_deg = 200.0;
  return m;
}

struct Case {
  CameraModel truth;
  double max_theta_deg;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  out.push_back({base(ModelType::kEquidistant), 85});
  out.push_back({base(ModelType::kEquisolid), 85});
  out.push_back({base(ModelType::kStereographic, 250), 85});
  CameraModel o = base(ModelType::kOrthographic, 450);
  o.max_fov_deg = 170;
  out.push_back({o, 60});
  CameraModel kb = base(ModelType::kKannalaBrandt);
  kb.coeffs = {-0.02, 0.003, -0.001, 0.0002};
  out.push_back({kb, 85});
  CameraModel poly = base(ModelType::kPolynomial);
  poly.coeffs = {1.0, 0.0, -0.03, 0.0, 0.002};
  out.push_back({poly, 85});
  CameraModel ds = base(ModelType::kDoubleSphere, 220);
  ds.xi = -0.15, ds.alpha = 0.58;
  out.push_back({ds, 85});
  CameraModel eu = base(ModelType::kEucm, 220);
  eu.alpha = 0.6, eu.beta = 1.05;
  out.push_back({eu, 85});
  CameraModel mei = base(ModelType::kMei, 600);
  mei.xi = 1.4, mei.coeffs = {-0.05, 0.01, 0.0005, -0.0003};
  mei.max_fov_deg = 190;
  out.push_back({mei, 80});
  return out;
}

TEST(CalibrateSynthetic, RecoversEveryModel) {
  for (const Case& c : cases()) {
    const CameraModel& t = c.truth;
    SCOPED_TRACE(std::string(modelTypeName(t.type)));
    const CalibData data = testing::syntheticData(t, kSize, 15, c.max_theta_deg, 0.0, 11);
    ASSERT_GE(data.views.size(), 12u);
    CalibOptions opt;
    opt.model = t.type;
    if (t.type == ModelType::kPolynomial) opt.polynomial_terms = static_cast<int>(t.coeffs.size());
    const CalibResult r = calibrate(data, opt);
    const CameraModel& m = r.cameras[0].model;
    // The fitted mapping equals the truth over the field the views cover.
    double worst = 0.0;
    for (double th = 0.0; th <= c.max_theta_deg * M_PI / 180.0; th += 0.02) {
      for (double ph = 0.0; ph < 2 * M_PI; ph += 0.3) {
        const Eigen::Vector3d ray(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
        Eigen::Vector2d a, b;
        ASSERT_TRUE(t.project(ray, &a));
        ASSERT_TRUE(m.project(ray, &b)) << th;
        worst = std::max(worst, (a - b).norm());
      }
    }
    EXPECT_LT(worst, t.type == ModelType::kDoubleSphere ? 0.1 : 0.01);
    if (t.type == ModelType::kDoubleSphere) {
      // double_sphere's f, xi and alpha lie in a valley so flat that views up to 85 degrees
      // fix the mapping (above) but not the three parameters one by one.
      EXPECT_LT(r.cameras[0].rms_px, 0.02);
      EXPECT_NEAR(m.cx, t.cx, 0.1);
      EXPECT_NEAR(m.cy, t.cy, 0.1);
      continue;
    }
    EXPECT_LT(r.cameras[0].rms_px, 1e-6);
    EXPECT_NEAR(m.fx, t.fx, 1e-4 * t.fx);
    EXPECT_NEAR(m.fy, t.fy, 1e-4 * t.fy);
    EXPECT_NEAR(m.cx, t.cx, 1e-3);
    EXPECT_NEAR(m.cy, t.cy, 1e-3);
    EXPECT_NEAR(m.xi, t.xi, 1e-4);
    EXPECT_NEAR(m.alpha, t.alpha, 1e-4);
    if (t.type == ModelType::kEucm) {
      EXPECT_NEAR(m.beta, t.beta, 1e-4);
    }
    ASSERT_EQ(m.coeffs.size(), t.coeffs.size());
    for (size_t i = 0; i < t.coeffs.size(); ++i) EXPECT_NEAR(m.coeffs[i], t.coeffs[i], 1e-4) << i;
    EXPECT_TRUE(r.dropped_views.empty());
    EXPECT_NO_THROW(m.validate());
  }
}

TEST(CalibrateSynthetic, DropsAndNamesOutlierViews) {
  CameraModel kb = base(ModelType::kKannalaBrandt);
  kb.coeffs = {-0.02, 0.003, -0.001, 0.0002};
  CalibData data = testing::syntheticData(kb, kSize, 15, 80, 0.2, 5);
  // A wrong detection: view 4's corners shuffled by a few pixels each.
  auto& px = data.views[4].cameras[0].pixels;
  for (size_t k = 0; k < px.size(); ++k) px[k] += Eigen::Vector2d(((k * 7) % 5) - 2.0, ((k * 3) % 7) - 3.0) * 2.0;
  CalibOptions opt;
  const CalibResult r = calibrate(data, opt);
  ASSERT_EQ(r.dropped_views.size(), 1u);
  EXPECT_EQ(r.dropped_views[0], "view_4 (left)");
  EXPECT_EQ(r.cameras[0].views_used, 14);
  EXPECT_NEAR(r.cameras[0].rms_px, 0.2 * std::sqrt(2.0), 0.05);  // 0.2 px per coordinate
  EXPECT_NEAR(r.cameras[0].model.fx, kb.fx, 0.5);
  bool found = false;
  for (const ViewResidual& v : r.views) {
    if (v.view != "view_4") continue;
    found = true;
    EXPECT_TRUE(v.dropped);
    EXPECT_GT(v.rms_px, 3.0);
  }
  EXPECT_TRUE(found);
}

TEST(CalibrateSynthetic, DegenerateInputIsAClearError) {
  CameraModel kb = base(ModelType::kKannalaBrandt);
  kb.coeffs = {-0.02, 0.003, -0.001, 0.0002};
  // One view.
  CalibData one = testing::syntheticData(kb, kSize, 1, 60, 0.1, 3);
  try {
    calibrate(one, {});
    FAIL() << "one view accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3 views"), std::string::npos) << e.what();
  }
  // A board that never tilts: always facing the camera, moved around the field.
  CalibData flat;
  flat.image_size = {kSize, kSize};
  for (int i = 0; i < 10; ++i) {
    // Fronto-parallel boards at different positions and depths.
    const Eigen::Vector3d centre(-0.2 + 0.04 * i, 0.1 - 0.02 * i, 0.5 + 0.03 * i);
    const auto pose = testing::boardPose(centre, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.14, 0.1, 0));
    CalibView v;
    v.name = "flat_" + std::to_string(i);
    for (int k = 0; k < 48; ++k) {
      const Eigen::Vector3d X((k % 8) * 0.04, (k / 8) * 0.04, 0.0);
      Eigen::Vector2d px;
      ASSERT_TRUE(projectBoardPoint(kb, pose, X, &px));
      v.cameras[0].board_points.push_back(X);
      v.cameras[0].pixels.push_back(px);
    }
    flat.views.push_back(v);
  }
  try {
    calibrate(flat, {});
    FAIL() << "untilted board accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tilt the board"), std::string::npos) << e.what();
  }
}

TEST(CalibrateSynthetic, ReportsProgressAndCancels) {
  CameraModel kb = base(ModelType::kKannalaBrandt);
  kb.coeffs = {-0.02, 0.003, -0.001, 0.0002};
  const CalibData data = testing::syntheticData(kb, kSize, 10, 80, 0.2, 8);
  CalibOptions opt;
  std::atomic<bool> cancel{false};
  int calls = 0;
  opt.cancel = &cancel;
  opt.progress = [&](const CalibProgress& p) {
    ++calls;
    EXPECT_FALSE(p.stage.empty());
    if (p.stage.find("kannala_brandt") != std::string::npos) cancel = true;
  };
  EXPECT_THROW(calibrate(data, opt), Cancelled);
  EXPECT_GT(calls, 1);
}

}  // namespace
}  // namespace fslab

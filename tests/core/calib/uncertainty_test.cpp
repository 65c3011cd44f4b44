// Projection uncertainty against a Monte-Carlo spread: synthetic corners of a known
// kannala_brandt camera with Gaussian noise, calibrated once (the linearised sigma from the
// residuals and J^T J) and re-solved many times with fresh noise (the spread of the
// re-solved models' projections of fixed directions). The two must agree within 30 %.
// Also: the grid and the figures at the angles agree with projectionCovariance, the
// uncertainty grows with fewer views, and cross-validation on noisy views gives held-out
// rms a little above the fit's.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/calib/bundle.h"
#include "core/calib/calibrate.h"
#include "core/calib/bundle.h"
#include "core/calib/uncertainty.h"
#include "tests/core/calib/synthetic_views.h"

namespace fslab {
namespace {

const Eigen::Vector2i kSize(640, 480);
constexpr double kNoisePx = 0.3;

CameraModel truth() {
  CameraModel m;
  m.type = ModelType::kKannalaBrandt;
  m.fx = 200.0, m.fy = 200.4, m.cx = 321.2, m.cy = 238.7;
  m.coeffs = {-0.02, 0.003, -0.001, 0.0002};
  m.max_fov_deg = 200.0;
  return m;
}

CalibData withNoise(const CalibData& clean, unsigned seed) {
  CalibData d = clean;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, kNoisePx);
  for (auto& v : d.views) {
    for (auto& px : v.cameras[0].pixels) px += Eigen::Vector2d(n(rng), n(rng));
  }
  return d;
}

Eigen::Vector3d direction(double theta_deg, double phi_deg) {
  const double t = theta_deg * M_PI / 180.0, p = phi_deg * M_PI / 180.0;
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

TEST(ProjectionUncertainty, LinearisedSigmaMatchesMonteCarloSpread) {
  const CalibData clean = testing::syntheticData(truth(), kSize, 10, 70.0, 0.0, 7);
  ASSERT_EQ(clean.views.size(), 10u);
  CalibOptions opt;
  opt.model = ModelType::kKannalaBrandt;
  opt.cross_validate = false;
  const CalibResult r = calibrate(withNoise(clean, 1), opt);
  ASSERT_TRUE(r.cameras[0].uncertainty);
  const ProjectionUncertainty& u = *r.cameras[0].uncertainty;
  EXPECT_NEAR(u.noise_px, kNoisePx, 0.1 * kNoisePx);  // estimated from the residuals

  // Re-solves: fresh noise on the same corners, started from the first solution.
  const std::vector<double> start = paramsFromModel(r.cameras[0].model);
  std::vector<PoseVec> start_poses(r.cameras[0].board_poses.begin(), r.cameras[0].board_poses.end());
  struct Probe {
    double theta, phi;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    Eigen::Matrix2d sum2 = Eigen::Matrix2d::Zero();
  };
  std::vector<Probe> probes;
  for (double theta : {0.0, 30.0, 60.0, u.max_theta_seen_deg}) {
    for (double phi : {0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0}) probes.push_back({theta, phi});
  }
  constexpr int kTrials = 150;
  for (int t = 0; t < kTrials; ++t) {
    const CalibData d = withNoise(clean, 100 + t);
    std::vector<const BoardObservation*> obs;
    for (const auto& v : d.views) obs.push_back(&v.cameras[0]);
    std::vector<double> intr = start;
    std::vector<PoseVec> poses = start_poses;
    solveMono(opt.model, &intr, &poses, obs, SolveSettings{});
    CameraModel m = modelFromParams(opt.model, intr);
    m.max_fov_deg = 200.0;
    for (Probe& p : probes) {
      Eigen::Vector2d px;
      ASSERT_TRUE(m.project(direction(p.theta, p.phi), &px));
      p.sum += px;
      p.sum2 += px * px.transpose();
    }
  }
  for (size_t a = 0; a < 4; ++a) {
    double mc_worst = 0.0, lin_worst = 0.0;
    for (size_t k = 0; k < 8; ++k) {
      const Probe& p = probes[a * 8 + k];
      const Eigen::Vector2d mean = p.sum / kTrials;
      const Eigen::Matrix2d mc = (p.sum2 - kTrials * mean * mean.transpose()) / (kTrials - 1);
      Eigen::Matrix2d lin;
      ASSERT_TRUE(projectionCovariance(r.cameras[0].model, u.covariance, direction(p.theta, p.phi), &lin));
      const double s_mc = worstDirectionSigma(mc), s_lin = worstDirectionSigma(lin);
      EXPECT_NEAR(s_lin / s_mc, 1.0, 0.3) << "theta " << p.theta << " phi " << p.phi << ": linearised " << s_lin
                                          << " px, Monte Carlo " << s_mc << " px";
      mc_worst = std::max(mc_worst, s_mc);
      lin_worst = std::max(lin_worst, s_lin);
    }
    std::printf("theta %5.1f deg: sigma linearised %.4f px, Monte Carlo %.4f px (worst of 8 azimuths)\n",
                probes[a * 8].theta, lin_worst, mc_worst);
  }
}

TEST(ProjectionUncertainty, FiguresGridAndFewerViews) {
  const CalibData clean = testing::syntheticData(truth(), kSize, 12, 70.0, 0.0, 3);
  CalibOptions opt;
  opt.model = ModelType::kKannalaBrandt;
  const CalibResult r = calibrate(withNoise(clean, 2), opt);
  ASSERT_TRUE(r.cameras[0].uncertainty);
  const ProjectionUncertainty& u = *r.cameras[0].uncertainty;
  const CameraModel& m = r.cameras[0].model;
  // 0, 30, 60, 90 deg and the largest angle seen, all in this 640 x 480 image (f 200 px).
  ASSERT_EQ(u.at_angles.size(), 5u);
  EXPECT_EQ(u.at_angles[3].theta_deg, 90.0);
  EXPECT_GT(u.max_theta_seen_deg, 60.0);
  EXPECT_LT(u.max_theta_seen_deg, 90.0);
  Eigen::Matrix2d c0;
  ASSERT_TRUE(projectionCovariance(m, u.covariance, Eigen::Vector3d::UnitZ(), &c0));
  EXPECT_NEAR(u.at_angles[0].sigma_px, worstDirectionSigma(c0), 1e-12);
  // The axis: sigma of (cx, cy) itself.
  EXPECT_NEAR(c0(0, 0), u.covariance(2, 2), 1e-12);
  EXPECT_NEAR(c0(1, 1), u.covariance(3, 3), 1e-12);
  // Past what the boards covered the model is extrapolated: sigma at 90 deg is larger.
  EXPECT_GT(u.at_angles[3].sigma_px, u.at_angles.back().sigma_px);

  // The grid: 64 cells along the long side, the centre cell's value that of its pixel's
  // direction, every cell of this image inside the field of view.
  EXPECT_EQ(u.step_px, 10);
  EXPECT_EQ(u.cols, 64);
  EXPECT_EQ(u.rows, 48);
  Eigen::Vector3d ray;
  const int i = 24, j = 32;
  ASSERT_TRUE(m.unproject(Eigen::Vector2d(u.step_px * j + 4.5, u.step_px * i + 4.5), &ray));
  Eigen::Matrix2d cc;
  ASSERT_TRUE(projectionCovariance(m, u.covariance, ray, &cc));
  EXPECT_NEAR(u.grid[i * u.cols + j], worstDirectionSigma(cc), 1e-6);
  for (float v : u.grid) EXPECT_TRUE(std::isfinite(v));

  // Fewer views (the first 4 of the 12): every figure is less certain.
  CalibData few = withNoise(clean, 2);
  few.views.resize(4);
  const CalibResult rf = calibrate(few, opt);
  ASSERT_TRUE(rf.cameras[0].uncertainty);
  EXPECT_GT(rf.cameras[0].uncertainty->at_angles[0].sigma_px, 1.3 * u.at_angles[0].sigma_px);
  EXPECT_GT(rf.cameras[0].uncertainty->at_angles[2].sigma_px, 1.3 * u.at_angles[2].sigma_px);

  // Cross-validation: 6 and 6 views; a model fitted to noisy corners does a little worse
  // on views it has not seen, and about as well as the noise allows.
  ASSERT_TRUE(r.cameras[0].cross_validation);
  const CrossValidation& cv = *r.cameras[0].cross_validation;
  EXPECT_EQ(cv.even_views, 6);
  EXPECT_EQ(cv.odd_views, 6);
  const double noise_rms = kNoisePx * std::sqrt(2.0);
  for (double held : {cv.even_on_odd_rms_px, cv.odd_on_even_rms_px}) {
    EXPECT_GT(held, 0.9 * noise_rms);
    EXPECT_LT(held, 1.3 * noise_rms);
  }
  EXPECT_GT(cv.even_on_odd_rms_px, cv.odd_fit_rms_px);
  EXPECT_GT(cv.odd_on_even_rms_px, cv.even_fit_rms_px);
  // Four views: halves of 2, too few to cross-validate.
  EXPECT_FALSE(rf.cameras[0].cross_validation);
}

}  // namespace
}  // namespace fslab

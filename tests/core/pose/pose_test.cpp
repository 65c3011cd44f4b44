// refineRigPose / initialPose against ground truth: known landmarks projected through a
// 214-degree equidistant stereo rig at a known pose, with 0.3 px Gaussian noise.
#include <cmath>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/pose/absolute_pose.h"
#include "core/pose/pose_estimator.h"
#include "core/util/error.h"

namespace fslab {
namespace {

using ::testing::HasSubstr;

constexpr double kDeg = M_PI / 180.0;

CameraModel fisheye214() {
  CameraModel m;
  m.type = ModelType::kEquidistant;
  m.fx = m.fy = 407.7;
  m.cx = m.cy = 767.5;
  m.max_fov_deg = 214.0;
  return m;
}

double angleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b) / kDeg;
}

// Rotates `pose` by `angle_deg` about `axis` (world frame, about its own centre) and
// moves it by `shift`.
Pose perturbed(const Pose& pose, const Eigen::Vector3d& axis, double angle_deg,
               const Eigen::Vector3d& shift) {
  Pose p = pose;
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(angle_deg * kDeg, axis.normalized())) *
                  pose.orientation;
  p.position += shift;
  return p;
}

class PoseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Left camera 1.2 m above the floor, looking forward (+Z) and down; image right is
    // world -X (spec's example orientation, tilted down).
    const Eigen::Vector3d z = Eigen::Vector3d(0, -0.7, 1).normalized();
    const Eigen::Vector3d x(-1, 0, 0);
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Matrix3d world_from_left;
    world_from_left << x, y, z;
    Pose left;
    left.orientation = Eigen::Quaterniond(world_from_left);
    left.position = Eigen::Vector3d(0.1, 1.2, -1.8);
    // Right camera 0.2 m toward the left camera's +x, turned by 1 degree.
    Pose right;
    right.orientation = left.orientation * Eigen::AngleAxisd(1.0 * kDeg, Eigen::Vector3d::UnitY());
    right.position = left.worldFromCam(Eigen::Vector3d(0.2, 0.01, 0.0));

    for (const char* name : {"left", "right"}) {
      RigCamera cam;
      cam.name = name;
      cam.width = cam.height = 1536;
      cam.model = fisheye214();
      truth_.cameras.push_back(cam);
    }
    truth_.cameras[0].pose = left;
    truth_.cameras[1].pose = right;

    // Landmarks at given incidence angles in the left camera, some past 90 degrees.
    const double thetas[] = {10, 30, 45, 60, 75, 85, 95, 100, 50, 20, 70, 98};
    for (int i = 0; i < 12; ++i) {
      const double theta = thetas[i] * kDeg, phi = i * 137.5 * kDeg;
      const Eigen::Vector3d dir(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                std::cos(theta));
      Landmark lm;
      lm.id = "L" + std::to_string(i + 1);
      lm.position = left.worldFromCam((1.5 + 0.8 * (i % 4)) * dir);
      landmarks_.landmarks.push_back(lm);
    }
    std::mt19937 rng(42);
    std::normal_distribution<double> noise(0.0, 0.3);
    for (const RigCamera& cam : truth_.cameras) {
      for (const Landmark& lm : landmarks_.landmarks) {
        const Eigen::Vector3d p = cam.pose->camFromWorld(lm.position);
        Eigen::Vector2d px;
        // Keep a little inside the field of view so a perturbed start still sees it.
        if (std::acos(p.normalized().z()) > 104 * kDeg || !cam.model.project(p, &px)) continue;
        obs_[cam.name][lm.id] = px + Eigen::Vector2d(noise(rng), noise(rng));
      }
    }
    start_ = truth_;
    start_.cameras[0].pose = perturbed(*truth_.cameras[0].pose, Eigen::Vector3d(1, 2, 0.5), 5.0,
                                       Eigen::Vector3d(0.06, -0.05, 0.06));
    start_.cameras[1].pose = perturbed(*truth_.cameras[1].pose, Eigen::Vector3d(-1, 0.3, 1), 5.0,
                                       Eigen::Vector3d(-0.07, 0.04, 0.057));
  }

  void expectNearTruth(const Rig& rig) const {
    for (size_t c = 0; c < truth_.cameras.size(); ++c) {
      SCOPED_TRACE(truth_.cameras[c].name);
      ASSERT_TRUE(rig.cameras[c].pose);
      EXPECT_LT((rig.cameras[c].pose->position - truth_.cameras[c].pose->position).norm(), 0.005);
      EXPECT_LT(angleDeg(rig.cameras[c].pose->orientation, truth_.cameras[c].pose->orientation), 0.1);
    }
  }

  Rig truth_, start_;
  Landmarks landmarks_;
  ObservationSet obs_;
};

TEST_F(PoseTest, SetupHasRaysPastNinetyDegrees) {
  int past90 = 0;
  for (const auto& [id, px] : obs_["left"]) {
    Eigen::Vector3d ray;
    ASSERT_TRUE(truth_.cameras[0].model.unproject(px, &ray));
    if (ray.z() < 0) ++past90;
  }
  EXPECT_GE(past90, 3);
  EXPECT_GE(obs_["left"].size(), 8u);
  EXPECT_GE(obs_["right"].size(), 8u);
  // The start is really 10 cm / 5 degrees off.
  EXPECT_NEAR(angleDeg(start_.cameras[0].pose->orientation, truth_.cameras[0].pose->orientation), 5.0, 1e-9);
  EXPECT_GT((start_.cameras[0].pose->position - truth_.cameras[0].pose->position).norm(), 0.09);
}

TEST_F(PoseTest, IndependentFromPerturbedStart) {
  const PoseResult r = refineRigPose(start_, landmarks_, obs_);
  expectNearTruth(r.rig);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.rms_px, 0.6);
  EXPECT_GT(r.rms_px, 0.1);  // the noise is there: a fit at 0 would mean a broken residual
  ASSERT_EQ(r.cameras.size(), 2u);
  for (const CameraFit& fit : r.cameras) {
    EXPECT_EQ(fit.inliers, fit.observations) << fit.camera;
    EXPECT_FALSE(fit.from_initial_pose);
    EXPECT_GT(fit.position_sigma_m, 0.0);
    EXPECT_LT(fit.position_sigma_m, 0.02);
  }
  EXPECT_EQ(r.residuals.size(), obs_["left"].size() + obs_["right"].size());
  for (const LandmarkResidual& res : r.residuals) {
    EXPECT_FALSE(res.outlier) << res.camera << " " << res.landmark_id;
    EXPECT_NEAR((res.predicted - res.observed - res.residual).norm(), 0.0, 1e-12);
  }
}

TEST_F(PoseTest, JointKeepsTheRigRelation) {
  // Move the whole rig rigidly: the relation stays the calibrated one.
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(5.0 * kDeg, Eigen::Vector3d(0.3, 1, -0.4).normalized()));
  const Eigen::Vector3d shift(0.05, 0.06, -0.06);
  Rig start = truth_;
  const Eigen::Vector3d pivot = truth_.cameras[0].pose->position;
  for (RigCamera& cam : start.cameras) {
    cam.pose->orientation = turn * cam.pose->orientation;
    cam.pose->position = turn * (cam.pose->position - pivot) + pivot + shift;
  }
  PoseOptions options;
  options.joint = true;
  const PoseResult r = refineRigPose(start, landmarks_, obs_, options);
  expectNearTruth(r.rig);
  EXPECT_TRUE(r.converged);
  const Pose& l = *r.rig.cameras[0].pose;
  const Pose& rt = *r.rig.cameras[1].pose;
  const Pose& tl = *truth_.cameras[0].pose;
  const Pose& tr = *truth_.cameras[1].pose;
  EXPECT_NEAR((l.camFromWorld(rt.position) - tl.camFromWorld(tr.position)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(angleDeg(l.orientation.conjugate() * rt.orientation,
                       tl.orientation.conjugate() * tr.orientation), 0.0, 1e-6);
}

TEST_F(PoseTest, OutlierIsFlaggedAndDoesNotSpoilThePose) {
  ObservationSet obs = obs_;
  obs["left"]["L3"] += Eigen::Vector2d(30.0 / std::sqrt(2.0), -30.0 / std::sqrt(2.0));
  for (bool joint : {false, true}) {
    SCOPED_TRACE(joint ? "joint" : "independent");
    PoseOptions options;
    options.joint = joint;
    const PoseResult r = refineRigPose(joint ? truth_ : start_, landmarks_, obs, options);
    expectNearTruth(r.rig);
    int flagged = 0;
    for (const LandmarkResidual& res : r.residuals) {
      if (!res.outlier) continue;
      ++flagged;
      EXPECT_EQ(res.camera, "left");
      EXPECT_EQ(res.landmark_id, "L3");
      EXPECT_NEAR(res.norm_px, 30.0, 2.0);
    }
    EXPECT_EQ(flagged, 1);
  }
}

TEST_F(PoseTest, NoPriorReachesTheSameAccuracy) {
  Rig no_pose = truth_;
  for (RigCamera& cam : no_pose.cameras) cam.pose.reset();
  ObservationSet obs = obs_;
  obs["right"]["L2"] += Eigen::Vector2d(25.0, 18.0);  // and an outlier among them
  const PoseResult r = refineRigPose(no_pose, landmarks_, obs);
  expectNearTruth(r.rig);
  for (const CameraFit& fit : r.cameras) EXPECT_TRUE(fit.from_initial_pose);

  PoseOptions options;
  options.joint = true;
  options.use_prior = false;  // joint: the relation from the poses, the start from none
  const PoseResult j = refineRigPose(start_, landmarks_, obs_, options);
  // start_'s relation is not the true one, so only the reference camera is checked.
  EXPECT_LT((j.rig.cameras[0].pose->position - truth_.cameras[0].pose->position).norm(), 0.005);
  EXPECT_LT(angleDeg(j.rig.cameras[0].pose->orientation, truth_.cameras[0].pose->orientation), 0.1);
}

TEST_F(PoseTest, InitialPoseAloneIsClose) {
  std::vector<PointObservation> obs;
  for (const auto& [id, px] : obs_["left"]) obs.push_back({id, landmarks_.find(id)->position, px});
  const Pose p = initialPose(truth_.cameras[0], obs);
  EXPECT_LT((p.position - truth_.cameras[0].pose->position).norm(), 0.05);
  EXPECT_LT(angleDeg(p.orientation, truth_.cameras[0].pose->orientation), 1.0);
}

TEST_F(PoseTest, TooFewLandmarksIsAnInputError) {
  ObservationSet obs = obs_;
  while (obs["right"].size() > 3) obs["right"].erase(obs["right"].begin());
  try {
    refineRigPose(start_, landmarks_, obs);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("camera 'right'"));
    EXPECT_THAT(e.what(), HasSubstr("3 landmarks"));
  }
  ObservationSet none = obs_;
  none.erase("left");
  EXPECT_THROW(refineRigPose(start_, landmarks_, none), InputError);
  // Joint mode may use the two cameras together, but 3 observations are still too few.
  PoseOptions joint;
  joint.joint = true;
  ObservationSet three;
  three["left"] = {*obs_["left"].begin(), *std::next(obs_["left"].begin())};
  three["right"] = {*obs_["right"].begin()};
  EXPECT_THROW(refineRigPose(truth_, landmarks_, three, joint), InputError);
}

// Landmarks on one line (8 of them) and on a thin strip about a line: the rotation
// about that line is not determined.
TEST_F(PoseTest, CollinearLandmarksAreAnInputError) {
  for (double across_m : {0.0, 0.004}) {
    SCOPED_TRACE(across_m);
    Landmarks line;
    ObservationSet obs;
    for (int i = 0; i < 8; ++i) {
      Landmark lm;
      lm.id = "C" + std::to_string(i);
      lm.position = Eigen::Vector3d(-1.5 + 0.4 * i, (i % 2) * across_m, 1.0);
      line.landmarks.push_back(lm);
      for (const RigCamera& cam : truth_.cameras) {
        Eigen::Vector2d px;
        ASSERT_TRUE(cam.model.project(cam.pose->camFromWorld(lm.position), &px));
        obs[cam.name][lm.id] = px;
      }
    }
    for (bool joint : {false, true}) {
      PoseOptions options;
      options.joint = joint;
      try {
        refineRigPose(joint ? truth_ : start_, line, obs, options);
        FAIL() << "no error, joint " << joint;
      } catch (const InputError& e) {
        EXPECT_THAT(e.what(), HasSubstr(joint ? "rig (joint)" : "camera 'left'"));
        EXPECT_THAT(e.what(), ::testing::AnyOf(HasSubstr("collinear"), HasSubstr("poorly")));
      }
    }
  }
}

TEST_F(PoseTest, BadDataIsAnInputError) {
  ObservationSet obs = obs_;
  obs["left"]["L1"] = Eigen::Vector2d(NAN, 3.0);
  EXPECT_THROW(refineRigPose(start_, landmarks_, obs), InputError);
  obs = obs_;
  obs["left"]["nope"] = Eigen::Vector2d(1, 2);
  EXPECT_THROW(refineRigPose(start_, landmarks_, obs), InputError);
  obs = obs_;
  obs["middle"]["L1"] = Eigen::Vector2d(1, 2);
  EXPECT_THROW(refineRigPose(start_, landmarks_, obs), InputError);
  Landmarks bad = landmarks_;
  bad.landmarks[0].position.x() = INFINITY;
  EXPECT_THROW(refineRigPose(start_, bad, obs_), InputError);
  PoseOptions options;
  options.huber_px = 0.0;
  EXPECT_THROW(refineRigPose(start_, landmarks_, obs_, options), InputError);
  // Joint mode takes the relation from the rig's poses: they must be there.
  Rig no_right = start_;
  no_right.cameras[1].pose.reset();
  options = PoseOptions();
  options.joint = true;
  EXPECT_THROW(refineRigPose(no_right, landmarks_, obs_, options), InputError);
}

}  // namespace
}  // namespace fslab

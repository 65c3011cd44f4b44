// refineRigPose / initialPose against ground truth: known landmarks projected through a
// 214-degree equidistant stereo rig at a known pose, with 0.3 px Gaussian noise; and
// what a result says about itself (per-camera fits, rejection, the relation change).
#include <cmath>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/pose/absolute_pose.h"
#include "core/pose/detect_and_refine.h"
#include "core/pose/pose_estimator.h"
#include "core/pose/pose_json.h"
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

  static PoseOptions independent() {
    PoseOptions options;
    options.joint = false;
    return options;
  }

  // Noise-free observations of the landmarks from `rig`.
  ObservationSet exactObservations(const Rig& rig) const {
    ObservationSet out;
    for (const RigCamera& cam : rig.cameras) {
      for (const auto& [id, px] : obs_.at(cam.name)) {
        Eigen::Vector2d exact;
        EXPECT_TRUE(cam.model.project(cam.pose->camFromWorld(landmarks_.find(id)->position), &exact));
        out[cam.name][id] = exact;
      }
    }
    return out;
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
  const PoseResult r = refineRigPose(start_, landmarks_, obs_, independent());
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
    options.max_rms_px = 10.0;  // one 30 px outlier in 11 is 9 px rms over all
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
    const CameraFit& left = r.cameras[0];
    EXPECT_EQ(left.inliers, left.observations - 1);
    EXPECT_LT(left.rms_px, 0.6);
    // 30 px among the rest: sqrt(30^2 / n) over all of them.
    EXPECT_NEAR(left.rms_all_px, std::sqrt(900.0 / left.observations), 0.3);
    // At the default bound (3 px) the same solve is rejected, naming the camera and the
    // observation.
    options.max_rms_px = PoseOptions().max_rms_px;
    try {
      refineRigPose(joint ? truth_ : start_, landmarks_, obs, options);
      FAIL() << "not rejected";
    } catch (const PoseRejected& e) {
      EXPECT_THAT(e.what(), HasSubstr("camera 'left' keeps " + std::to_string(left.inliers) + " of " +
                                      std::to_string(left.observations)));
      EXPECT_THAT(e.what(), HasSubstr("L3 30."));
      EXPECT_THAT(e.what(), ::testing::Not(HasSubstr("camera 'right' keeps")));
      EXPECT_NEAR(e.result().cameras[0].rms_all_px, left.rms_all_px, 0.05);
    }
  }
}

TEST_F(PoseTest, NoPriorReachesTheSameAccuracy) {
  Rig no_pose = truth_;
  for (RigCamera& cam : no_pose.cameras) cam.pose.reset();
  ObservationSet obs = obs_;
  obs["right"]["L2"] += Eigen::Vector2d(25.0, 18.0);  // and an outlier among them
  PoseOptions lenient = independent();
  lenient.max_rms_px = 10.0;
  const PoseResult r = refineRigPose(no_pose, landmarks_, obs, lenient);
  expectNearTruth(r.rig);
  for (const CameraFit& fit : r.cameras) EXPECT_TRUE(fit.from_initial_pose);

  PoseOptions options;
  options.joint = true;
  options.use_prior = false;  // joint: the relation from the poses, the start from none
  const PoseResult j = refineRigPose(truth_, landmarks_, obs_, options);
  expectNearTruth(j.rig);
  for (const CameraFit& fit : j.cameras) EXPECT_TRUE(fit.from_initial_pose);
  // start_'s relation is 10 cm / 5 degrees off: joint mode cannot fit both cameras with
  // it, from any start (this was once accepted with the right camera all outliers).
  EXPECT_THROW(refineRigPose(start_, landmarks_, obs_, options), PoseRejected);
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
    refineRigPose(start_, landmarks_, obs, independent());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("camera 'right'"));
    EXPECT_THAT(e.what(), HasSubstr("3 landmarks"));
  }
  ObservationSet none = obs_;
  none.erase("left");
  EXPECT_THROW(refineRigPose(start_, landmarks_, none, independent()), InputError);
  // Joint mode: the right camera's 3 observations cannot check the relation.
  try {
    refineRigPose(truth_, landmarks_, obs);
    FAIL() << "no error";
  } catch (const PoseRejected& e) {
    EXPECT_THAT(e.what(), HasSubstr("camera 'right' keeps 3 of 3"));
    EXPECT_THAT(e.what(), HasSubstr("observe more"));
  }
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
  PoseOptions zero_bound;
  zero_bound.max_rms_px = 0.0;
  EXPECT_THROW(refineRigPose(truth_, landmarks_, obs_, zero_bound), InputError);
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

// Each camera moved by `shift_m` and turned by `angle_deg` about its own random axis:
// the rig's left-right relation is off (issue 12's drifted rig: 5 cm and 3 degrees).
Rig drifted(const Rig& rig, unsigned seed, double shift_m, double angle_deg) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Rig out = rig;
  for (RigCamera& cam : out.cameras) {
    const Eigen::Vector3d axis(n(rng), n(rng), n(rng));
    const Eigen::Vector3d dir(n(rng), n(rng), n(rng));
    *cam.pose = perturbed(*cam.pose, axis, angle_deg, shift_m * dir.normalized());
  }
  return out;
}

// Joint mode against the drifted rig fails for every seed, naming a camera with its
// inliers and rms and saying what to do; independent mode solves the same data.
TEST_F(PoseTest, DriftedRigIsRejectedByNameForEverySeed) {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE(seed);
    const Rig rig = drifted(truth_, seed, 0.05, 3.0);
    try {
      refineRigPose(rig, landmarks_, obs_);
      FAIL() << "the joint pose was accepted";
    } catch (const PoseRejected& e) {
      const std::string what = e.what();
      EXPECT_THAT(what, HasSubstr("rig (joint): rejected: camera '"));
      EXPECT_THAT(what, HasSubstr(" observations as inliers"));
      EXPECT_THAT(what, HasSubstr("px over all of them (bound 3.0 px)"));
      EXPECT_THAT(what, HasSubstr("recalibrate the rig, or solve each camera on its own"));
      // A rejected camera really is bad, and its numbers are in the result.
      int rejected = 0;
      for (const CameraFit& f : e.result().cameras) {
        if (f.inliers >= 4 && f.rms_all_px <= 3.0) continue;
        ++rejected;
        EXPECT_THAT(what, HasSubstr("camera '" + f.camera + "' keeps " + std::to_string(f.inliers) + " of " +
                                    std::to_string(f.observations)));
      }
      EXPECT_GE(rejected, 1);
      // Independent solves beside the joint one measured the relation change: the
      // drift put in, within the landmarks' noise.
      const Pose& l = *rig.cameras[0].pose;
      const Pose& r = *rig.cameras[1].pose;
      const Pose& tl = *truth_.cameras[0].pose;
      const Pose& tr = *truth_.cameras[1].pose;
      const double drift_m = (l.camFromWorld(r.position) - tl.camFromWorld(tr.position)).norm();
      const double drift_deg = angleDeg(l.orientation.conjugate() * r.orientation, tl.orientation.conjugate() * tr.orientation);
      ASSERT_EQ(e.result().relation_changes.size(), 1u);
      EXPECT_NEAR(e.result().relation_changes[0].translation_m, drift_m, 0.005);
      EXPECT_NEAR(e.result().relation_changes[0].rotation_deg, drift_deg, 0.1);
      EXPECT_THAT(what, HasSubstr("solved on its own, 'right' sits"));
    } catch (const InputError& e) {
      FAIL() << "not a PoseRejected: " << e.what();
    }
    const PoseResult alone = refineRigPose(rig, landmarks_, obs_, independent());
    expectNearTruth(alone.rig);
  }
}

// The true rig: every observation an inlier, per-camera rms as the noise put in (the
// fit takes 6 of 2n degrees of freedom), poses at the truth, no warning.
TEST_F(PoseTest, GoodRigPassesWithPerCameraNumbersAsTheNoise) {
  Rig start = truth_;
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(4.0 * kDeg, Eigen::Vector3d(1, -0.5, 0.3).normalized()));
  const Eigen::Vector3d pivot = truth_.cameras[0].pose->position;
  for (RigCamera& cam : start.cameras) {
    cam.pose->orientation = turn * cam.pose->orientation;
    cam.pose->position = turn * (cam.pose->position - pivot) + pivot + Eigen::Vector3d(0.04, -0.03, 0.05);
  }
  const ObservationSet exact = exactObservations(truth_);
  const PoseResult r = refineRigPose(start, landmarks_, obs_);
  expectNearTruth(r.rig);
  ASSERT_EQ(r.cameras.size(), 2u);
  double sum2 = 0.0;
  int n = 0;
  for (const CameraFit& f : r.cameras) {
    SCOPED_TRACE(f.camera);
    // The noise each camera's observations carry (truth: observed - exact).
    double noise2 = 0.0;
    for (const auto& [id, px] : obs_.at(f.camera)) noise2 += (px - exact.at(f.camera).at(id)).squaredNorm();
    const double noise_rms = std::sqrt(noise2 / obs_.at(f.camera).size());
    sum2 += noise2;
    n += static_cast<int>(obs_.at(f.camera).size());
    EXPECT_EQ(f.observations, static_cast<int>(obs_.at(f.camera).size()));
    EXPECT_EQ(f.inliers, f.observations);
    EXPECT_EQ(f.outside_view, 0);
    EXPECT_DOUBLE_EQ(f.rms_px, f.rms_all_px);
    EXPECT_GT(f.rms_all_px, 0.7 * noise_rms);
    EXPECT_LT(f.rms_all_px, 1.1 * noise_rms);
  }
  EXPECT_NEAR(r.rms_all_px, std::sqrt(sum2 / n), 0.3 * std::sqrt(sum2 / n));
  // Solved alone, the right camera lands within the landmarks' noise of the relation.
  ASSERT_EQ(r.relation_changes.size(), 1u);
  const RelationChange& c = r.relation_changes[0];
  EXPECT_EQ(c.camera, "right");
  EXPECT_EQ(c.reference, "left");
  EXPECT_FALSE(c.applied);
  EXPECT_NEAR(c.baseline_m, 0.2, 0.001);
  EXPECT_LT(c.rotation_deg, 3 * c.rotation_sigma_deg);
  EXPECT_LT(c.translation_m, 3 * c.translation_sigma_m);
  EXPECT_GT(c.rotation_sigma_deg, 0.0);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings[0].message;
  // The report holds the same numbers.
  const nlohmann::json j = poseResultToJson(r);
  EXPECT_EQ(j["cameras"][1]["inliers"], r.cameras[1].inliers);
  EXPECT_DOUBLE_EQ(j["cameras"][1]["rms_all_px"].get<double>(), r.cameras[1].rms_all_px);
  EXPECT_DOUBLE_EQ(j["relation_changes"][0]["rotation_deg"].get<double>(), c.rotation_deg);
}

// The right camera of the rig file moved relative to the left by a known amount; noise-
// free observations of the true rig. Independent solves recover the truth, so the change
// they report is that amount: it warns above the tolerance (1 mm / 0.02 deg), not below.
// Joint mode keeps the drifted relation and warns that the landmarks disagree.
TEST_F(PoseTest, RelationChangeWarnsAtAKnownDriftAndNotBelow) {
  const ObservationSet exact = exactObservations(truth_);
  struct Case {
    double shift_mm, turn_deg;
    bool warns;
  };
  for (const Case& k : {Case{3.0, 0.0, true}, Case{0.0, 0.05, true}, Case{0.5, 0.01, false}}) {
    SCOPED_TRACE(testing::Message() << k.shift_mm << " mm, " << k.turn_deg << " deg");
    Rig rig = truth_;
    Pose& right = *rig.cameras[1].pose;
    const Eigen::Vector3d axis = Eigen::Vector3d(0.2, 1, -0.3).normalized();
    right.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(k.turn_deg * kDeg, axis)) * right.orientation;
    right.position += rig.cameras[0].pose->rayToWorld(Eigen::Vector3d(0, 0.6, 0.8)) * k.shift_mm / 1000.0;

    const PoseResult r = refineRigPose(rig, landmarks_, exact, independent());
    ASSERT_EQ(r.relation_changes.size(), 1u);
    const RelationChange& c = r.relation_changes[0];
    EXPECT_TRUE(c.applied);
    EXPECT_NEAR(c.translation_m * 1000.0, k.shift_mm, 0.01);
    EXPECT_NEAR(c.rotation_deg, k.turn_deg, 1e-4);
    ASSERT_EQ(r.warnings.size(), k.warns ? 1u : 0u);
    if (k.warns) {
      EXPECT_EQ(r.warnings[0].code, "relation_changed");
      EXPECT_THAT(r.warnings[0].message, HasSubstr("moved 'right' relative to 'left'"));
      EXPECT_THAT(r.warnings[0].message, HasSubstr("Heights hang on this relation"));
    }

    const PoseResult j = refineRigPose(rig, landmarks_, exact);
    ASSERT_EQ(j.relation_changes.size(), 1u);
    EXPECT_FALSE(j.relation_changes[0].applied);
    EXPECT_NEAR(j.relation_changes[0].rotation_deg, k.turn_deg, 1e-4);
    ASSERT_EQ(j.warnings.size(), k.warns ? 1u : 0u);
    if (k.warns) {
      EXPECT_EQ(j.warnings[0].code, "relation_disagrees");
    }
  }
}

// A tracker keeps and compares with the relation of the rig it started from, frame
// after frame, not with the previous frame's.
TEST_F(PoseTest, TrackerComparesWithTheStartRelation) {
  PoseOptions options = independent();
  DetectOptions detect;
  detect.pose = options;
  Rig start = truth_;
  start.cameras[1].pose->position += Eigen::Vector3d(0.004, 0, 0);  // 4 mm off
  PoseTracker tracker(start, landmarks_, detect);
  const ObservationSet exact = exactObservations(truth_);
  for (int frame = 0; frame < 2; ++frame) {
    SCOPED_TRACE(frame);
    const PoseResult r = tracker.update(exact);
    ASSERT_EQ(r.relation_changes.size(), 1u);
    EXPECT_NEAR(r.relation_changes[0].translation_m, 0.004, 1e-5);
    ASSERT_EQ(r.warnings.size(), 1u);
  }
}

}  // namespace
}  // namespace fslab

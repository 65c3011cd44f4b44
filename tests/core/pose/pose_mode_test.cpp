// Which pose mode is the default for a rig whose left-right relation comes from a
// stereo calibration (docs/quality.md, "Pose"): measured on builtinScene("floor")'s rig
// and 12 landmarks. The rig file is the truth with a realistic stereo-calibration error
// in its relation (0.2 mm, 0.01 deg); the landmarks file is the truth with 2 mm of
// survey error per axis; the observations are the true projections with 0.3 px of
// detection noise (the marker detector's rms on the rendered scene is 0.2 px). Heights
// hang on the relation the solve ends with: joint keeps the calibration's, independent
// replaces it by what two 12-landmark solves say.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/pose/pose_estimator.h"
#include "core/synth/scene.h"

namespace fslab {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kSeeds = 16;

Eigen::Vector3d randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

// The right camera's position in the left camera's frame, and the rotation between them.
struct Relation {
  Eigen::Vector3d position;
  Eigen::Quaterniond rotation;
};
Relation relationOf(const Rig& rig) {
  const Pose& l = *rig.left().pose;
  const Pose& r = *rig.right().pose;
  return {l.camFromWorld(r.position), l.orientation.conjugate() * r.orientation};
}

struct Errors {
  double relation_mm = 0, relation_deg = 0;  // the solved relation against the true one
  double left_mm = 0, left_deg = 0;          // the left camera's pose against its truth
};
Errors errorsOf(const Rig& solved, const Rig& truth) {
  const Relation s = relationOf(solved), t = relationOf(truth);
  return {(s.position - t.position).norm() * 1000.0, s.rotation.angularDistance(t.rotation) / kDeg,
          (solved.left().pose->position - truth.left().pose->position).norm() * 1000.0,
          solved.left().pose->orientation.angularDistance(truth.left().pose->orientation) / kDeg};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return 0.5 * (v[(v.size() - 1) / 2] + v[v.size() / 2]);
}

TEST(PoseMode, JointKeepsAStereoCalibrationsRelationBetterThanIndependentSolves) {
  const Scene scene = builtinScene("floor");
  const Rig& truth = scene.rig;
  const Landmarks true_landmarks = scene.landmarks();
  ASSERT_EQ(true_landmarks.landmarks.size(), 12u);
  std::vector<double> joint_deg, indep_deg, joint_mm, indep_mm, joint_left_mm, indep_left_mm;
  int indep_warned = 0, joint_warned = 0;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    std::normal_distribution<double> px_noise(0.0, 0.3), survey(0.0, 0.002);
    // The calibrated rig: the true relation off by 0.2 mm and 0.01 degrees, the whole
    // rig 5 cm and 3 degrees from where it stands (the approximate start).
    Rig rig = truth;
    Pose& right = *rig.right().pose;
    right.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * kDeg, randomUnit(rng))) * right.orientation;
    right.position += 0.0002 * randomUnit(rng);
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(3.0 * kDeg, randomUnit(rng)));
    const Eigen::Vector3d pivot = rig.left().pose->position, shift = 0.05 * randomUnit(rng);
    for (RigCamera& cam : rig.cameras) {
      cam.pose->orientation = turn * cam.pose->orientation;
      cam.pose->position = turn * (cam.pose->position - pivot) + pivot + shift;
    }
    Landmarks landmarks = true_landmarks;
    for (Landmark& l : landmarks.landmarks) l.position += Eigen::Vector3d(survey(rng), survey(rng), survey(rng));
    ObservationSet obs;
    for (const RigCamera& cam : truth.cameras) {
      for (const Landmark& l : true_landmarks.landmarks) {
        Eigen::Vector2d px;
        ASSERT_TRUE(cam.model.project(cam.pose->camFromWorld(l.position), &px));
        obs[cam.name][l.id] = px + Eigen::Vector2d(px_noise(rng), px_noise(rng));
      }
    }
    PoseOptions joint, independent;
    joint.joint = true;
    independent.joint = false;
    const PoseResult j = refineRigPose(rig, landmarks, obs, joint);
    const PoseResult i = refineRigPose(rig, landmarks, obs, independent);
    const Errors ej = errorsOf(j.rig, truth), ei = errorsOf(i.rig, truth);
    joint_deg.push_back(ej.relation_deg);
    indep_deg.push_back(ei.relation_deg);
    joint_mm.push_back(ej.relation_mm);
    indep_mm.push_back(ei.relation_mm);
    joint_left_mm.push_back(ej.left_mm);
    indep_left_mm.push_back(ei.left_mm);
    indep_warned += !i.warnings.empty();
    joint_warned += !j.warnings.empty();
    // Joint keeps the calibration's relation exactly.
    EXPECT_NEAR(ej.relation_deg, 0.01, 1e-6);
    EXPECT_NEAR(ej.relation_mm, 0.2, 1e-3 + 0.01);
  }
  std::printf("relation error, median over %d seeds: joint %.3f mm %.4f deg, independent %.3f mm %.4f deg; "
              "left camera position error: joint %.2f mm, independent %.2f mm; warned: joint %d, independent %d\n",
              kSeeds, median(joint_mm), median(joint_deg), median(indep_mm), median(indep_deg), median(joint_left_mm),
              median(indep_left_mm), joint_warned, indep_warned);
  // Independent solves lose the calibration's relation by several times its error, and
  // say so; joint keeps it and, the landmarks agreeing with it within their noise, is
  // quiet.
  EXPECT_GT(median(indep_deg), 3 * median(joint_deg));
  EXPECT_GT(median(indep_mm), 3 * median(joint_mm));
  EXPECT_GE(indep_warned, kSeeds / 2);
  EXPECT_LE(joint_warned, 1);
  // The rig's pose itself is no worse for being joint.
  EXPECT_LE(median(joint_left_mm), median(indep_left_mm));
  EXPECT_TRUE(PoseOptions().joint);
}

}  // namespace
}  // namespace fslab

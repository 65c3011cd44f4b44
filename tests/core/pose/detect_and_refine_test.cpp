// The loop of the floor-plane rectification paper, section II, on rendered images of builtinScene("floor") (12
// ArUco markers around the room, grey noise sigma 1): from poses 10 cm / 5 degrees off,
// marker detection near the predictions and refinement reach the true poses.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/pose/detect_and_refine.h"
#include "core/pose/marker_detector.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "core/util/error.h"

namespace fslab {
namespace {

constexpr double kDeg = M_PI / 180.0;

double angleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b) / kDeg;
}

class DetectAndRefineTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(builtinScene("floor"));
    rendered_ = new RenderedScene(renderScene(*scene_));
  }
  static void TearDownTestSuite() {
    delete rendered_;
    delete scene_;
  }

  const Rig& truth() const { return rendered_->rig; }
  CameraImages images() const { return {{"left", rendered_->left}, {"right", rendered_->right}}; }

  // Each camera moved by 10 cm and turned by 5 degrees, about different axes.
  Rig perturbedIndependently() const {
    Rig rig = truth();
    const Eigen::Vector3d axes[2] = {{1, 2, 0.5}, {-1, 0.3, 1}};
    const Eigen::Vector3d shifts[2] = {{0.06, -0.05, 0.06}, {-0.07, 0.04, 0.057}};
    for (int c = 0; c < 2; ++c) {
      Pose& p = *rig.cameras[c].pose;
      p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(5 * kDeg, axes[c].normalized())) * p.orientation;
      p.position += shifts[c];
    }
    return rig;
  }

  // The whole rig moved rigidly by 10 cm and 5 degrees.
  Rig perturbedRigidly() const {
    Rig rig = truth();
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(5 * kDeg, Eigen::Vector3d(0.3, 1, -0.4).normalized()));
    const Eigen::Vector3d pivot = truth().cameras[0].pose->position;
    for (RigCamera& cam : rig.cameras) {
      cam.pose->orientation = turn * cam.pose->orientation;
      cam.pose->position = turn * (cam.pose->position - pivot) + pivot + Eigen::Vector3d(0.05, 0.06, -0.06);
    }
    return rig;
  }

  static DetectOptions independent() {
    DetectOptions options;
    options.pose.joint = false;
    return options;
  }

  void expectNearTruth(const Rig& rig) const {
    for (size_t c = 0; c < truth().cameras.size(); ++c) {
      SCOPED_TRACE(truth().cameras[c].name);
      EXPECT_LT((rig.cameras[c].pose->position - truth().cameras[c].pose->position).norm(), 0.005);
      EXPECT_LT(angleDeg(rig.cameras[c].pose->orientation, truth().cameras[c].pose->orientation), 0.1);
    }
  }

  static Scene* scene_;
  static RenderedScene* rendered_;
};

Scene* DetectAndRefineTest::scene_ = nullptr;
RenderedScene* DetectAndRefineTest::rendered_ = nullptr;

// At the true pose, every visible marker is found where the renderer says its centre is.
TEST_F(DetectAndRefineTest, MarkersAreFoundAtTheirTruePixels) {
  const ObservationSet found = detectLandmarks(truth(), rendered_->landmarks, images());
  double sum2 = 0.0;
  int n = 0;
  for (const RigCamera& cam : truth().cameras) {
    SCOPED_TRACE(cam.name);
    const auto& expected = rendered_->observations.cameras.at(cam.name);
    const auto& got = found.at(cam.name);
    EXPECT_GE(got.size(), 8u);
    EXPECT_GE(got.size() + 2, expected.size());  // at most two lost (e.g. seen edge-on)
    for (const auto& [id, px] : got) {
      ASSERT_TRUE(expected.count(id)) << id;
      EXPECT_LT((px - expected.at(id)).norm(), 1.0) << id;
      sum2 += (px - expected.at(id)).squaredNorm();
      ++n;
    }
  }
  // Seen here: 0.01 .. 0.53 px, rms 0.2 px at grey noise sigma 1.
  EXPECT_LT(std::sqrt(sum2 / n), 0.35);
}

TEST_F(DetectAndRefineTest, IndependentFromPerturbedStart) {
  const DetectResult r = detectAndRefine(perturbedIndependently(), rendered_->landmarks, images(), independent());
  expectNearTruth(r.pose.rig);
  EXPECT_TRUE(r.converged);
  EXPECT_GE(r.loop_iterations, 2);
  EXPECT_LT(r.pose.rms_px, 1.0);
  EXPECT_GE(r.observations.at("left").size(), 8u);
  EXPECT_GE(r.observations.at("right").size(), 8u);
}

TEST_F(DetectAndRefineTest, JointFromPerturbedStart) {
  const DetectResult r = detectAndRefine(perturbedRigidly(), rendered_->landmarks, images());
  expectNearTruth(r.pose.rig);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(r.pose.warnings.empty()) << r.pose.warnings[0].message;
  // The independent start: its relation is 10 cm and 5 degrees off, and one rig pose
  // cannot fit both cameras' markers.
  try {
    detectAndRefine(perturbedIndependently(), rendered_->landmarks, images());
    FAIL() << "accepted";
  } catch (const PoseRejected& e) {
    EXPECT_NE(std::string(e.what()).find("recalibrate the rig"), std::string::npos) << e.what();
  }
}

// A recording: the second frame starts where the first ended and settles at once.
TEST_F(DetectAndRefineTest, TrackerStartsFromThePreviousFrame) {
  PoseTracker tracker(perturbedIndependently(), rendered_->landmarks, independent());
  const DetectResult first = tracker.update(images());
  expectNearTruth(tracker.rig());
  const DetectResult second = tracker.update(images());
  expectNearTruth(tracker.rig());
  EXPECT_LT(second.loop_iterations, first.loop_iterations);
}

// Without any pose the markers are searched in the whole image; the loop then refines.
TEST_F(DetectAndRefineTest, NoStartingPose) {
  Rig rig = truth();
  for (RigCamera& cam : rig.cameras) cam.pose.reset();
  const DetectResult r = detectAndRefine(rig, rendered_->landmarks, images(), independent());
  expectNearTruth(r.pose.rig);
  // Joint mode has no relation to keep without poses: it says so.
  EXPECT_THROW(detectAndRefine(rig, rendered_->landmarks, images()), InputError);
}

TEST_F(DetectAndRefineTest, BadImagesAreInputErrors) {
  CameraImages missing = {{"left", rendered_->left}};
  EXPECT_THROW(detectAndRefine(truth(), rendered_->landmarks, missing), InputError);
  cv::Mat small;
  cv::resize(rendered_->right, small, cv::Size(), 0.5, 0.5);
  CameraImages wrong = {{"left", rendered_->left}, {"right", small}};
  EXPECT_THROW(detectAndRefine(truth(), rendered_->landmarks, wrong), InputError);
  // A blank image: no markers, too few landmarks.
  CameraImages blank = {{"left", rendered_->left},
                        {"right", cv::Mat(rendered_->right.size(), CV_8UC1, cv::Scalar(90))}};
  EXPECT_THROW(detectAndRefine(truth(), rendered_->landmarks, blank), InputError);
  Landmark unknown = rendered_->landmarks.landmarks[0];
  unknown.marker->dictionary = "DICT_9X9_1";
  EXPECT_THROW(detectMarkerNear(rendered_->left, truth().cameras[0].model, *unknown.marker,
                                truth().cameras[0].pose->camFromWorld(unknown.position)),
               InputError);
}

}  // namespace
}  // namespace fslab

#include "core/pose/detect_and_refine.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace fslab {

void DetectOptions::check() const {
  pose.check();
  marker.check();
  auto fail = [](const std::string& what) { throw InputError("detection options: " + what); };
  if (max_loop_iterations < 1) fail("max_loop_iterations: must be >= 1");
  if (!(converged_position_m > 0)) fail("converged_position_m: must be > 0");
  if (!(converged_orientation_deg > 0)) fail("converged_orientation_deg: must be > 0");
}

namespace {

cv::Mat grayImage(const RigCamera& cam, const CameraImages& images) {
  auto it = images.find(cam.name);
  if (it == images.end() || it->second.empty()) {
    throw InputError("images: no image for camera '" + cam.name + "'");
  }
  const cv::Mat& image = it->second;
  if (image.cols != cam.width || image.rows != cam.height) {
    throw InputError("images: camera '" + cam.name + "': image is " + std::to_string(image.cols) +
                     "x" + std::to_string(image.rows) + ", the rig says " +
                     std::to_string(cam.width) + "x" + std::to_string(cam.height));
  }
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw InputError("images: camera '" + cam.name + "': expected an 8-bit grey or colour image");
  }
  if (image.channels() == 1) return image;
  cv::Mat gray;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  return gray;
}

bool insideImage(const RigCamera& cam, const Eigen::Vector2d& px) {
  return px.x() >= -0.5 && px.y() >= -0.5 && px.x() <= cam.width - 0.5 && px.y() <= cam.height - 0.5;
}

bool unmasked(const RigCamera& cam, const Eigen::Vector2d& px) {
  if (cam.mask.empty()) return true;
  const int u = std::clamp(static_cast<int>(std::lround(px.x())), 0, cam.mask.cols - 1);
  const int v = std::clamp(static_cast<int>(std::lround(px.y())), 0, cam.mask.rows - 1);
  return cam.mask.at<unsigned char>(v, u) != 0;
}

double angleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b) * 180.0 / M_PI;
}

}  // namespace

ObservationSet detectLandmarks(const Rig& rig, const Landmarks& landmarks,
                               const CameraImages& images, const MarkerDetectOptions& options) {
  options.check();
  ObservationSet out;
  for (const RigCamera& cam : rig.cameras) {
    const cv::Mat gray = grayImage(cam, images);
    auto& found = out[cam.name];
    if (!cam.pose) {
      // No prediction: search the whole image once per dictionary in use.
      std::map<std::string, std::map<int, Eigen::Vector2d>> by_dictionary;
      for (const Landmark& lm : landmarks.landmarks) {
        if (!lm.marker || lm.marker->type != "aruco") continue;
        auto it = by_dictionary.find(lm.marker->dictionary);
        if (it == by_dictionary.end()) {
          it = by_dictionary.emplace(lm.marker->dictionary,
                                     detectMarkersInImage(gray, lm.marker->dictionary)).first;
        }
        auto hit = it->second.find(lm.marker->id);
        if (hit != it->second.end() && unmasked(cam, hit->second)) found[lm.id] = hit->second;
      }
      continue;
    }
    for (const Landmark& lm : landmarks.landmarks) {
      if (!lm.marker) continue;
      const Eigen::Vector3d ray = cam.pose->camFromWorld(lm.position);
      Eigen::Vector2d predicted;
      if (!cam.model.project(ray, &predicted) || !insideImage(cam, predicted)) continue;
      const auto pixel = detectMarkerNear(gray, cam.model, *lm.marker, ray, options);
      if (pixel && insideImage(cam, *pixel) && unmasked(cam, *pixel)) found[lm.id] = *pixel;
    }
  }
  return out;
}

DetectResult detectAndRefine(const Rig& rig, const Landmarks& landmarks,
                             const CameraImages& images, const DetectOptions& options,
                             const Rig* relation) {
  options.check();
  DetectResult result;
  Rig current = rig;
  for (int round = 0; round < options.max_loop_iterations; ++round) {
    result.observations = detectLandmarks(current, landmarks, images, options.marker);
    result.pose = refineRigPose(current, landmarks, result.observations, options.pose, relation ? relation : &rig);
    result.loop_iterations = round + 1;
    double moved_m = 0.0, turned_deg = 0.0;
    for (size_t c = 0; c < current.cameras.size(); ++c) {
      const auto& before = current.cameras[c].pose;
      const Pose& after = *result.pose.rig.cameras[c].pose;
      if (!before) {
        moved_m = turned_deg = INFINITY;  // started without a pose: go round again
        continue;
      }
      moved_m = std::max(moved_m, (after.position - before->position).norm());
      turned_deg = std::max(turned_deg, angleDeg(after.orientation, before->orientation));
    }
    current = result.pose.rig;
    if (moved_m < options.converged_position_m && turned_deg < options.converged_orientation_deg) {
      result.converged = true;
      break;
    }
  }
  return result;
}

DetectResult PoseTracker::update(const CameraImages& images) {
  DetectResult result = detectAndRefine(rig_, landmarks_, images, options_, &calibrated_);
  rig_ = result.pose.rig;
  return result;
}

PoseResult PoseTracker::update(const ObservationSet& observations) {
  PoseResult result = refineRigPose(rig_, landmarks_, observations, options_.pose, &calibrated_);
  rig_ = result.rig;
  return result;
}

}  // namespace fslab

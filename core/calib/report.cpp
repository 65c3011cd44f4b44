#include "core/calib/report.h"

#include <string>

namespace fslab::calib {
namespace {

nlohmann::json residualsJson(const ViewResidual& v) {
  nlohmann::json r = nlohmann::json::array();
  for (const auto& e : v.residuals) {
    if (e.allFinite()) {
      r.push_back({e.x(), e.y()});
    } else {
      r.push_back(nullptr);
    }
  }
  return r;
}

nlohmann::json detectionJson(const DetectionReport& d, int num_cameras) {
  nlohmann::json j = nlohmann::json::object();
  const char* names[2] = {"left", "right"};
  for (int c = 0; c < num_cameras; ++c) {
    nlohmann::json failed = nlohmann::json::array();
    int found = 0;
    for (const auto& im : d.cameras[c]) {
      if (im.found) {
        ++found;
      } else {
        failed.push_back({{"image", im.path}, {"reason", im.reason}});
      }
    }
    nlohmann::json cam = {{"images", d.cameras[c].size()}, {"found", found}, {"failed", failed}};
    if (d.circles[c]) {
      const auto& ci = *d.circles[c];
      cam["image_circle"] = {{"centre", {ci.centre.x(), ci.centre.y()}}, {"radius", ci.radius},
                             {"arc_deg", ci.arc_deg}, {"rms_px", ci.rms_px},
                             {"used_as_principal_point_start", d.circle_used[c]}};
    } else {
      cam["image_circle"] = nullptr;
    }
    j[names[c]] = cam;
  }
  j["right_grids_reversed"] = d.right_reordered;
  return j;
}

}  // namespace

nlohmann::json calibParametersJson(const CalibOptions& opt, const BoardSpec* board) {
  nlohmann::json params = {{"model", std::string(modelTypeName(opt.model))},
                           {"polynomial_terms", opt.polynomial_terms},
                           {"min_views", opt.min_views},
                           {"min_points_per_view", opt.min_points_per_view},
                           {"min_tilt_spread_deg", opt.min_tilt_spread_deg},
                           {"drop_outliers", opt.drop_outliers},
                           {"outlier_factor", opt.outlier_factor},
                           {"outlier_min_px", opt.outlier_min_px}};
  if (opt.stereo_fix_intrinsics) params["stereo_fix_intrinsics"] = true;
  if (board) params["board"] = board->toString();
  return params;
}

nlohmann::json calibResultsJson(const CalibData& data, const CalibResult& result, const Rig& rig,
                                const DetectionReport* detection) {
  nlohmann::json res = nlohmann::json::object();
  res["rms_px"] = data.num_cameras == 2 ? result.stereo_rms_px : result.cameras[0].rms_px;
  res["rms_definition"] = "sqrt(sum of squared corner errors / number of corners), as cv::fisheye::" +
                          std::string(data.num_cameras == 2 ? "stereoCalibrate" : "calibrate") + " returns it";
  nlohmann::json cams = nlohmann::json::array();
  for (size_t c = 0; c < result.cameras.size(); ++c) {
    cams.push_back({{"name", rig.cameras[c].name},
                    {"rms_px", result.cameras[c].rms_px},
                    {"views_used", result.cameras[c].views_used},
                    {"model", cameraModelToJson(result.cameras[c].model)}});
  }
  res["cameras"] = cams;
  if (result.R) {
    std::vector<double> R(9);
    for (int i = 0; i < 9; ++i) R[i] = (*result.R)(i / 3, i % 3);
    res["stereo"] = {{"rms_px", result.stereo_rms_px},
                     {"R", R},
                     {"T", {result.T->x(), result.T->y(), result.T->z()}},
                     {"convention", "X_right = R X_left + T (cv::fisheye::stereoCalibrate)"}};
  }
  nlohmann::json views = nlohmann::json::array();
  for (const auto& v : result.views) {
    views.push_back({{"view", v.view},
                     {"camera", v.camera == 0 ? "left" : "right"},
                     {"rms_px", v.rms_px},
                     {"max_px", v.max_px},
                     {"dropped", v.dropped},
                     {"corner_ids", v.corner_ids},
                     {"residuals_px", residualsJson(v)}});
  }
  res["views"] = views;
  res["dropped_views"] = result.dropped_views;
  if (detection) res["detection"] = detectionJson(*detection, data.num_cameras);
  return res;
}

}  // namespace fslab::calib

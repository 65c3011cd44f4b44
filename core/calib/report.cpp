#include "core/calib/report.h"

#include <cmath>
#include <string>

namespace fslab {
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

nlohmann::json detectionJson(const DetectionReport& d, const CalibData& data) {
  nlohmann::json j = nlohmann::json::object();
  for (int c = 0; c < data.num_cameras; ++c) {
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
    j[data.camera_names[c]] = cam;
  }
  j["right_grids_reversed"] = d.right_reordered;
  return j;
}

nlohmann::json uncertaintyJson(const ProjectionUncertainty& u) {
  nlohmann::json at = nlohmann::json::array();
  for (const auto& a : u.at_angles) at.push_back({{"theta_deg", a.theta_deg}, {"sigma_px", a.sigma_px}});
  nlohmann::json grid = nlohmann::json::array();
  for (int i = 0; i < u.rows; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < u.cols; ++j) {
      const float v = u.grid[static_cast<size_t>(i) * u.cols + j];
      if (std::isfinite(v)) {
        row.push_back(std::round(v * 1e4) / 1e4);
      } else {
        row.push_back(nullptr);
      }
    }
    grid.push_back(row);
  }
  return {{"noise_px", u.noise_px},
          {"max_theta_seen_deg", u.max_theta_seen_deg},
          {"at_angles", at},
          {"grid", {{"step_px", u.step_px}, {"sigma_px", grid}}},
          {"definition", "1-sigma of the projection of a camera-frame direction, worst direction in the image "
                         "(sqrt of the largest eigenvalue of J C J^T, C the intrinsics' covariance with the board "
                         "poses marginalised, noise_px from the residuals); at_angles: worst over azimuths"}};
}

nlohmann::json crossValidationJson(const std::optional<CrossValidation>& cv) {
  if (!cv) return nullptr;
  return {{"even_views", cv->even_views},
          {"odd_views", cv->odd_views},
          {"even_fit_rms_px", cv->even_fit_rms_px},
          {"odd_fit_rms_px", cv->odd_fit_rms_px},
          {"even_on_odd_rms_px", cv->even_on_odd_rms_px},
          {"odd_on_even_rms_px", cv->odd_on_even_rms_px}};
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
                           {"outlier_min_px", opt.outlier_min_px},
                           {"stereo_outlier_factor", opt.stereo_outlier_factor},
                           {"stereo_outlier_min_px", opt.stereo_outlier_min_px}};
  if (opt.stereo_fix_intrinsics) params["stereo_fix_intrinsics"] = true;
  if (!opt.keep_intrinsics_if_unsynchronised) params["keep_intrinsics_if_unsynchronised"] = false;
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
    const CameraCalibration& cc = result.cameras[c];
    nlohmann::json cam = {{"name", rig.cameras[c].name},
                          {"rms_px", cc.rms_px},
                          {"views_used", cc.views_used},
                          {"model", cameraModelToJson(cc.model)},
                          {"single_camera", {{"rms_px", cc.single_rms_px}, {"model", cameraModelToJson(cc.single_model)}}},
                          {"cross_validation", crossValidationJson(cc.cross_validation)}};
    cam["uncertainty"] = cc.uncertainty ? uncertaintyJson(*cc.uncertainty) : nlohmann::json(nullptr);
    cams.push_back(cam);
  }
  res["cameras"] = cams;
  if (result.R) {
    std::vector<double> R(9);
    for (int i = 0; i < 9; ++i) R[i] = (*result.R)(i / 3, i % 3);
    res["stereo"] = {{"rms_px", result.stereo_rms_px},
                     {"R", R},
                     {"T", {result.T->x(), result.T->y(), result.T->z()}},
                     {"baseline_m", result.T->norm()},
                     {"outlier_pairs", result.stereo_outliers},
                     {"intrinsics_refined", result.stereo_intrinsics_refined},
                     {"convention", "X_right = R X_left + T (cv::fisheye::stereoCalibrate)"}};
  }
  nlohmann::json views = nlohmann::json::array();
  for (const auto& v : result.views) {
    nlohmann::json view = {{"view", v.view},
                           {"camera", result.camera_names[v.camera]},
                           {"rms_px", v.rms_px},
                           {"max_px", v.max_px},
                           {"single_rms_px", v.single_rms_px},
                           {"dropped", v.dropped},
                           {"stereo_outlier", v.stereo_outlier},
                           {"corner_ids", v.corner_ids},
                           {"residuals_px", residualsJson(v)}};
    if (v.stereo_outlier) view["tied_rms_px"] = v.tied_rms_px;
    views.push_back(view);
  }
  res["views"] = views;
  res["dropped_views"] = result.dropped_views;
  res["stereo_outliers"] = result.stereo_outliers;
  res["warnings"] = result.warnings;
  if (detection) res["detection"] = detectionJson(*detection, data);
  return res;
}

}  // namespace fslab

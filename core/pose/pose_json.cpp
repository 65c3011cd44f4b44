#include "core/pose/pose_json.h"

namespace fslab {
namespace {

nlohmann::json vec(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

}  // namespace

nlohmann::json poseToJson(const Pose& pose) {
  const Eigen::Quaterniond& q = pose.orientation;
  return {{"position", {pose.position.x(), pose.position.y(), pose.position.z()}},
          {"orientation", {q.w(), q.x(), q.y(), q.z()}}};
}

nlohmann::json poseOptionsToJson(const PoseOptions& o) {
  return {{"joint", o.joint},
          {"use_prior", o.use_prior},
          {"huber_px", o.huber_px},
          {"outlier_px", o.outlier_px},
          {"max_outlier_rounds", o.max_outlier_rounds},
          {"max_iterations", o.max_iterations},
          {"min_landmarks", o.min_landmarks},
          {"pixel_sigma_px", o.pixel_sigma_px},
          {"max_position_sigma_m", o.max_position_sigma_m},
          {"max_orientation_sigma_deg", o.max_orientation_sigma_deg},
          {"ransac_max_hypotheses", o.ransac_max_hypotheses},
          {"ransac_threshold_px", o.ransac_threshold_px}};
}

nlohmann::json detectOptionsToJson(const DetectOptions& o) {
  return {{"pose", poseOptionsToJson(o.pose)},
          {"marker",
           {{"search_radius_px", o.marker.search_radius_px},
            {"margin_px", o.marker.margin_px},
            {"view_scale", o.marker.view_scale},
            {"subpixel_corners", o.marker.subpixel_corners}}},
          {"max_loop_iterations", o.max_loop_iterations},
          {"converged_position_m", o.converged_position_m},
          {"converged_orientation_deg", o.converged_orientation_deg}};
}

nlohmann::json poseResultToJson(const PoseResult& r) {
  nlohmann::json cameras = nlohmann::json::array();
  for (const CameraFit& f : r.cameras) {
    cameras.push_back({{"camera", f.camera},
                       {"observations", f.observations},
                       {"inliers", f.inliers},
                       {"rms_px", f.rms_px},
                       {"position_sigma_m", f.position_sigma_m},
                       {"orientation_sigma_deg", f.orientation_sigma_deg},
                       {"from_initial_pose", f.from_initial_pose}});
  }
  nlohmann::json residuals = nlohmann::json::array();
  for (const LandmarkResidual& res : r.residuals) {
    nlohmann::json j = {{"camera", res.camera},
                        {"landmark", res.landmark_id},
                        {"observed", vec(res.observed)},
                        {"projects", res.projects},
                        {"outlier", res.outlier}};
    if (res.projects) {
      j["predicted"] = vec(res.predicted);
      j["residual"] = vec(res.residual);
      j["norm_px"] = res.norm_px;
    }
    residuals.push_back(j);
  }
  return {{"rms_px", r.rms_px},
          {"iterations", r.iterations},
          {"converged", r.converged},
          {"cameras", cameras},
          {"residuals", residuals}};
}

}  // namespace fslab

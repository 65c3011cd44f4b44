#include "core/pose/pose_json.h"

#include <iomanip>
#include <sstream>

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
          {"max_rms_px", o.max_rms_px},
          {"relation_tolerance_m", o.relation_tolerance_m},
          {"relation_tolerance_deg", o.relation_tolerance_deg},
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

nlohmann::json poseWarningsToJson(const std::vector<PoseWarning>& warnings) {
  nlohmann::json out = nlohmann::json::array();
  for (const PoseWarning& w : warnings) out.push_back({{"code", w.code}, {"message", w.message}});
  return out;
}

nlohmann::json poseFitsToJson(const PoseResult& r) {
  nlohmann::json cameras = nlohmann::json::array();
  for (const CameraFit& f : r.cameras) {
    cameras.push_back({{"camera", f.camera},
                       {"observations", f.observations},
                       {"inliers", f.inliers},
                       {"outside_view", f.outside_view},
                       {"rms_px", f.rms_px},
                       {"rms_all_px", f.rms_all_px},
                       {"position_sigma_m", f.position_sigma_m},
                       {"orientation_sigma_deg", f.orientation_sigma_deg},
                       {"from_initial_pose", f.from_initial_pose}});
  }
  nlohmann::json relations = nlohmann::json::array();
  for (const RelationChange& c : r.relation_changes) {
    relations.push_back({{"camera", c.camera},
                         {"reference", c.reference},
                         {"translation_m", c.translation_m},
                         {"rotation_deg", c.rotation_deg},
                         {"translation_sigma_m", c.translation_sigma_m},
                         {"rotation_sigma_deg", c.rotation_sigma_deg},
                         {"baseline_m", c.baseline_m},
                         {"applied", c.applied}});
  }
  return {{"joint", r.joint},
          {"rms_px", r.rms_px},
          {"rms_all_px", r.rms_all_px},
          {"converged", r.converged},
          {"cameras", cameras},
          {"relation_changes", relations}};
}

nlohmann::json poseResultToJson(const PoseResult& r) {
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
  nlohmann::json j = poseFitsToJson(r);
  j["iterations"] = r.iterations;
  j["residuals"] = residuals;
  return j;
}

std::string poseFitsText(const PoseResult& r, const std::string& prefix) {
  std::ostringstream s;
  s << std::fixed;
  for (const CameraFit& f : r.cameras) {
    s << prefix << f.camera << ": " << f.inliers << "/" << f.observations << " inliers, rms "
      << std::setprecision(3) << f.rms_px << " px over inliers, " << f.rms_all_px << " px over all";
    if (f.outside_view) s << ", " << f.outside_view << " outside the view";
    s << "\n";
  }
  for (const RelationChange& c : r.relation_changes) {
    s << prefix << c.camera << " relative to " << c.reference << ": "
      << (c.applied ? "moved by " : "independent solves would move it by ") << std::setprecision(2)
      << c.translation_m * 1000.0 << " mm, " << std::setprecision(4) << c.rotation_deg << " deg (1 sigma "
      << std::setprecision(2) << c.translation_sigma_m * 1000.0 << " mm, " << std::setprecision(4)
      << c.rotation_sigma_deg << " deg)\n";
  }
  return s.str() + poseWarningsText(r, prefix);
}

std::string poseWarningsText(const PoseResult& r, const std::string& prefix) {
  std::string s;
  for (const PoseWarning& w : r.warnings) s += prefix + "warning " + w.code + ": " + w.message + "\n";
  return s;
}

}  // namespace fslab

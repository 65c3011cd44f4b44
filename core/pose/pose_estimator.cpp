#include "core/pose/pose_estimator.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include <ceres/ceres.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "core/pose/absolute_pose.h"
#include "core/pose/pose_checks.h"
#include "core/pose/reprojection_cost.h"
#include "core/util/error.h"

namespace fslab {

void PoseOptions::check() const {
  auto fail = [](const std::string& what) { throw InputError("pose options: " + what); };
  if (!(huber_px > 0)) fail("huber_px: must be > 0");
  if (!(outlier_px > 0)) fail("outlier_px: must be > 0");
  if (max_outlier_rounds < 1) fail("max_outlier_rounds: must be >= 1");
  if (max_iterations < 1) fail("max_iterations: must be >= 1");
  if (min_landmarks < 3) fail("min_landmarks: must be >= 3");
  if (!(max_rms_px > 0)) fail("max_rms_px: must be > 0");
  if (!(relation_tolerance_m > 0)) fail("relation_tolerance_m: must be > 0");
  if (!(relation_tolerance_deg > 0)) fail("relation_tolerance_deg: must be > 0");
  if (!(pixel_sigma_px > 0)) fail("pixel_sigma_px: must be > 0");
  if (!(max_position_sigma_m > 0)) fail("max_position_sigma_m: must be > 0");
  if (!(max_orientation_sigma_deg > 0)) fail("max_orientation_sigma_deg: must be > 0");
  if (ransac_max_hypotheses < 1) fail("ransac_max_hypotheses: must be >= 1");
  if (!(ransac_threshold_px > 0)) fail("ransac_threshold_px: must be > 0");
}

namespace {

// Landmarks whose spread across their best-fit line is below this fraction of their
// spread along it count as collinear.
constexpr double kCollinearRatio = 1e-3;

// One camera taking part in a solve, at a fixed camera_from_reference transform.
struct Member {
  int camera = 0;
  Eigen::Quaterniond cam_from_ref_q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d cam_from_ref_t = Eigen::Vector3d::Zero();
  std::vector<PointObservation> obs;
};

struct GroupSolution {
  Pose world_from_ref;
  std::vector<LandmarkResidual> residuals;  // members' observations in order
  int iterations = 0;
  bool converged = false;
  double position_sigma_m = 0.0, orientation_sigma_deg = 0.0;  // at pixel_sigma_px
};

Eigen::Vector3d camPoint(const Pose& world_from_ref, const Member& m, const Eigen::Vector3d& X) {
  return m.cam_from_ref_q * world_from_ref.camFromWorld(X) + m.cam_from_ref_t;
}

// Residuals of every observation at `pose`; outlier = does not project or is too far.
std::vector<LandmarkResidual> residualsAt(const Rig& rig, const std::vector<Member>& members,
                                          const Pose& pose, double outlier_px) {
  std::vector<LandmarkResidual> out;
  for (const Member& m : members) {
    const RigCamera& cam = rig.cameras[m.camera];
    for (const PointObservation& o : m.obs) {
      LandmarkResidual r;
      r.camera = cam.name;
      r.landmark_id = o.landmark_id;
      r.observed = o.pixel;
      r.projects = cam.model.project(camPoint(pose, m, o.point_in_world), &r.predicted);
      if (r.projects) {
        r.residual = r.predicted - r.observed;
        r.norm_px = r.residual.norm();
      }
      r.outlier = !r.projects || !(r.norm_px <= outlier_px);
      out.push_back(r);
    }
  }
  return out;
}

bool collinear(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::MatrixXd centred(points.size(), 3);
  for (size_t i = 0; i < points.size(); ++i) centred.row(i) = (points[i] - mean).transpose();
  const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues();
  return !(s(0) > 1e-9) || s(1) < kCollinearRatio * s(0);
}

void checkNotCollinear(const std::vector<Eigen::Vector3d>& points, const std::string& who) {
  if (collinear(points)) {
    throw InputError(who + ": the " + std::to_string(points.size()) +
                     " landmarks used are collinear, which leaves the rotation about their " +
                     "line undetermined; add landmarks off that line");
  }
}

// Uncertainty of the pose at the solution from the (unrobustified) Jacobian of the
// inlier residuals: covariance = sigma^2 (J^T J)^-1 over [rotation vector (rad, world
// frame), position (m)]. Throws InputError when the fit does not determine the pose.
void checkConditioning(const std::vector<ceres::CostFunction*>& costs, const double* q,
                       const double* p, const PoseOptions& options, const std::string& who,
                       GroupSolution* sol) {
  ceres::EigenQuaternionManifold manifold;
  Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus_jacobian;
  manifold.PlusJacobian(q, plus_jacobian.data());
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  for (ceres::CostFunction* cost : costs) {
    const double* params[2] = {q, p};
    double residual[2];
    Eigen::Matrix<double, 2, 4, Eigen::RowMajor> j_q;
    Eigen::Matrix<double, 2, 3, Eigen::RowMajor> j_p;
    double* jacobians[2] = {j_q.data(), j_p.data()};
    if (!cost->Evaluate(params, residual, jacobians)) continue;
    Eigen::Matrix<double, 2, 6> J;
    // Ceres' tangent vector is half the rotation vector: Plus(q, d) = [cos|d|, sin|d| d/|d|] q.
    J.leftCols<3>() = 0.5 * j_q * plus_jacobian;
    J.rightCols<3>() = j_p;
    H += J.transpose() * J;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(H);
  const double max_ev = eig.eigenvalues().maxCoeff();
  const double min_ev = eig.eigenvalues().minCoeff();
  bool singular = !(max_ev > 0) || !(min_ev > 1e-12 * max_ev);
  if (!singular) {
    const Eigen::Matrix<double, 6, 6> cov =
        options.pixel_sigma_px * options.pixel_sigma_px * H.inverse();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> rot(cov.topLeftCorner<3, 3>());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pos(cov.bottomRightCorner<3, 3>());
    sol->orientation_sigma_deg = std::sqrt(std::max(0.0, rot.eigenvalues().maxCoeff())) * 180 / M_PI;
    sol->position_sigma_m = std::sqrt(std::max(0.0, pos.eigenvalues().maxCoeff()));
    singular = !std::isfinite(sol->orientation_sigma_deg) || !std::isfinite(sol->position_sigma_m);
  }
  if (singular) {
    throw InputError(who + ": the landmarks do not determine the pose (the fit is singular: " +
                     "collinear or too few landmarks)");
  }
  if (sol->position_sigma_m > options.max_position_sigma_m ||
      sol->orientation_sigma_deg > options.max_orientation_sigma_deg) {
    std::ostringstream msg;
    msg << who << ": the landmarks determine the pose poorly (uncertainty " << sol->position_sigma_m
        << " m, " << sol->orientation_sigma_deg << " deg at " << options.pixel_sigma_px
        << " px image noise; limits " << options.max_position_sigma_m << " m, "
        << options.max_orientation_sigma_deg
        << " deg): the landmarks are nearly collinear or bunched; add landmarks spread "
           "over the view";
    throw InputError(msg.str());
  }
}

// Refines world_from_ref from the members' observations (section II), dropping
// outliers between rounds.
GroupSolution solveGroup(const Rig& rig, const std::vector<Member>& members, const Pose& start,
                         const PoseOptions& options, const std::string& who, bool count_landmarks) {
  GroupSolution sol;
  sol.world_from_ref = start;
  // Observations that do not project from the start cannot enter the first solve
  // (the cost would be undefined there); the outlier check may readmit them later.
  std::vector<LandmarkResidual> current = residualsAt(rig, members, start, options.outlier_px);
  std::vector<bool> use(current.size());
  for (size_t i = 0; i < current.size(); ++i) use[i] = current[i].projects;
  for (int round = 0; round < options.max_outlier_rounds; ++round) {
    std::vector<Eigen::Vector3d> used_points;
    for (size_t k = 0, i = 0; k < members.size(); ++k)
      for (const PointObservation& o : members[k].obs)
        if (use[i++]) used_points.push_back(o.point_in_world);
    const int n_used = static_cast<int>(used_points.size());
    // After the first solve, inliers too few, too collinear or (below) too bunched to
    // solve again end the rounds: the last solve and its flags stand, for the fit check
    // to name the cameras (refineRigPose rejects such a fit). The outcome then does not
    // hang on which of these the rounds ran into.
    const bool later = round > 0;
    if (later && (n_used < options.min_landmarks || collinear(used_points))) {
      sol.converged = false;
      break;
    }
    if (n_used < options.min_landmarks) {
      throw InputError(who + ": " + std::to_string(n_used) + " usable landmark observations" +
                       (count_landmarks ? "" : " over all cameras") + " (of " +
                       std::to_string(current.size()) + "); at least " +
                       std::to_string(options.min_landmarks) + " are needed");
    }
    checkNotCollinear(used_points, who);

    Eigen::Vector4d q = sol.world_from_ref.orientation.normalized().coeffs();  // x, y, z, w
    Eigen::Vector3d p = sol.world_from_ref.position;
    std::vector<std::unique_ptr<ceres::CostFunction>> owned;  // outlives `problem`
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    std::vector<ceres::CostFunction*> costs;
    for (size_t k = 0, i = 0; k < members.size(); ++k) {
      const Member& m = members[k];
      for (const PointObservation& o : m.obs) {
        if (!use[i++]) continue;
        owned.emplace_back(ReprojectionCost::create(rig.cameras[m.camera].model, o.point_in_world,
                                                    o.pixel, m.cam_from_ref_q, m.cam_from_ref_t));
        costs.push_back(owned.back().get());
        problem.AddResidualBlock(costs.back(), new ceres::HuberLoss(options.huber_px), q.data(),
                                 p.data());
      }
    }
    problem.SetManifold(q.data(), new ceres::EigenQuaternionManifold);
    ceres::Solver::Options solver_options;
    solver_options.linear_solver_type = ceres::DENSE_QR;
    solver_options.max_num_iterations = options.max_iterations;
    solver_options.function_tolerance = 1e-12;
    solver_options.parameter_tolerance = 1e-12;
    solver_options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    if (summary.termination_type == ceres::FAILURE) {
      throw InputError(who + ": the pose solve failed: " + summary.message);
    }
    sol.iterations += summary.num_successful_steps + summary.num_unsuccessful_steps;
    // An undetermined pose must not go on to judge outliers: check it after every solve.
    GroupSolution conditioned;
    try {
      checkConditioning(costs, q.data(), p.data(), options, who, &conditioned);
    } catch (const InputError&) {
      if (!later) throw;
      sol.converged = false;
      break;
    }
    sol.position_sigma_m = conditioned.position_sigma_m;
    sol.orientation_sigma_deg = conditioned.orientation_sigma_deg;
    sol.world_from_ref.orientation = Eigen::Quaterniond(q(3), q(0), q(1), q(2)).normalized();
    sol.world_from_ref.position = p;

    current = residualsAt(rig, members, sol.world_from_ref, options.outlier_px);
    bool changed = false;
    for (size_t i = 0; i < current.size(); ++i) changed = changed || current[i].outlier == use[i];
    if (!changed || round + 1 == options.max_outlier_rounds) {
      // The flags describe the final solve: an outlier is what it left out.
      for (size_t i = 0; i < current.size(); ++i) current[i].outlier = !use[i];
      sol.converged = summary.termination_type == ceres::CONVERGENCE && !changed;
      break;
    }
    for (size_t i = 0; i < current.size(); ++i) use[i] = !current[i].outlier;
  }
  sol.residuals = std::move(current);
  return sol;
}

std::string cameraList(const Rig& rig) {
  std::string s;
  for (const RigCamera& c : rig.cameras) s += (s.empty() ? "" : ", ") + c.name;
  return s;
}

// Observations per rig camera, checked against the rig and the landmarks.
std::vector<std::vector<PointObservation>> gather(const Rig& rig, const Landmarks& landmarks,
                                                  const ObservationSet& observations) {
  std::vector<std::vector<PointObservation>> per_camera(rig.cameras.size());
  for (const auto& [camera_name, by_id] : observations) {
    int index = -1;
    for (size_t c = 0; c < rig.cameras.size(); ++c)
      if (rig.cameras[c].name == camera_name) index = static_cast<int>(c);
    if (index < 0) {
      throw InputError("observations: camera '" + camera_name + "' is not in the rig (cameras: " +
                       cameraList(rig) + ")");
    }
    for (const auto& [id, pixel] : by_id) {
      const std::string where = "observations: camera '" + camera_name + "': landmark '" + id + "'";
      const Landmark* lm = landmarks.find(id);
      if (!lm) throw InputError(where + ": not in the landmarks");
      if (!pixel.allFinite()) throw InputError(where + ": pixel is not finite");
      if (!lm->position.allFinite()) {
        throw InputError("landmarks: '" + id + "': position is not finite");
      }
      per_camera[index].push_back({id, lm->position, pixel});
    }
  }
  return per_camera;
}

void checkPose(const RigCamera& cam) {
  if (cam.pose && (!cam.pose->position.allFinite() || !cam.pose->orientation.coeffs().allFinite() ||
                   !(cam.pose->orientation.norm() > 0))) {
    throw InputError("rig: camera '" + cam.name + "': pose is not finite");
  }
}

CameraFit fitOf(const std::string& camera, const GroupSolution& sol) {
  CameraFit fit = cameraFit(camera, sol.residuals);
  fit.position_sigma_m = sol.position_sigma_m;
  fit.orientation_sigma_deg = sol.orientation_sigma_deg;
  return fit;
}

void finish(PoseResult* result) {
  double sum2 = 0.0, sum2_all = 0.0;
  int n = 0, n_all = 0;
  for (const LandmarkResidual& r : result->residuals) {
    if (!r.projects) continue;
    sum2_all += r.norm_px * r.norm_px;
    ++n_all;
    if (r.outlier) continue;
    sum2 += r.norm_px * r.norm_px;
    ++n;
  }
  result->rms_px = n > 0 ? std::sqrt(sum2 / n) : 0.0;
  result->rms_all_px = n_all > 0 ? std::sqrt(sum2_all / n_all) : 0.0;
}

// The reference camera of the relation: "left", else the first.
int referenceCamera(const Rig& rig) {
  for (size_t c = 0; c < rig.cameras.size(); ++c)
    if (rig.cameras[c].name == "left") return static_cast<int>(c);
  return 0;
}

void checkObservedEnough(const RigCamera& cam, const std::vector<PointObservation>& obs,
                         const PoseOptions& options) {
  if (static_cast<int>(obs.size()) < options.min_landmarks) {
    throw InputError("camera '" + cam.name + "': " + std::to_string(obs.size()) +
                     " landmarks observed; at least " + std::to_string(options.min_landmarks) + " are needed");
  }
}

// Camera `c` solved on its own from `start`.
GroupSolution solveAlone(const Rig& rig, size_t c, const std::vector<PointObservation>& obs,
                         const Pose& start, const PoseOptions& options) {
  const std::string who = "camera '" + rig.cameras[c].name + "'";
  checkObservedEnough(rig.cameras[c], obs, options);
  Member m;
  m.camera = static_cast<int>(c);
  m.obs = obs;
  return solveGroup(rig, {m}, start, options, who, true);
}

// A solo solve with its sigmas scaled from pixel_sigma_px to the noise its residuals show.
SoloPose soloPose(const GroupSolution& sol, const std::string& camera, const PoseOptions& options) {
  const double scale = residualNoisePx(sol.residuals, camera) / options.pixel_sigma_px;
  return {sol.world_from_ref, sol.position_sigma_m * scale, sol.orientation_sigma_deg * scale};
}

// `relation` must describe the same cameras as `rig`.
void checkSameCameras(const Rig& rig, const Rig& relation) {
  bool same = rig.cameras.size() == relation.cameras.size();
  for (size_t c = 0; same && c < rig.cameras.size(); ++c) same = rig.cameras[c].name == relation.cameras[c].name;
  if (!same) {
    throw InputError("rig: the calibrated relation's cameras (" + cameraList(relation) +
                     ") are not the rig's (" + cameraList(rig) + ")");
  }
  for (const RigCamera& cam : relation.cameras) checkPose(cam);
}

}  // namespace

PoseResult refineRigPose(const Rig& rig, const Landmarks& landmarks,
                         const ObservationSet& observations, const PoseOptions& options,
                         const Rig* relation) {
  options.check();
  if (rig.cameras.empty()) throw InputError("rig: has no cameras");
  for (const RigCamera& cam : rig.cameras) {
    cam.model.validate();
    checkPose(cam);
  }
  const Rig& calibrated = relation ? *relation : rig;
  if (relation) checkSameCameras(rig, *relation);
  const std::vector<std::vector<PointObservation>> per_camera = gather(rig, landmarks, observations);
  const int ref = referenceCamera(rig);

  PoseResult result;
  result.joint = options.joint;
  result.rig = rig;
  result.converged = true;
  std::vector<std::optional<SoloPose>> solo(rig.cameras.size());

  if (!options.joint) {
    for (size_t c = 0; c < rig.cameras.size(); ++c) {
      const RigCamera& cam = rig.cameras[c];
      const bool from_initial = !options.use_prior || !cam.pose;
      checkObservedEnough(cam, per_camera[c], options);
      const Pose start = from_initial ? initialPose(cam, per_camera[c], options) : *cam.pose;
      const GroupSolution sol = solveAlone(rig, c, per_camera[c], start, options);
      result.rig.cameras[c].pose = sol.world_from_ref;
      result.residuals.insert(result.residuals.end(), sol.residuals.begin(), sol.residuals.end());
      result.iterations += sol.iterations;
      result.converged = result.converged && sol.converged;
      result.cameras.push_back(fitOf(cam.name, sol));
      result.cameras.back().from_initial_pose = from_initial;
      solo[c] = soloPose(sol, cam.name, options);
    }
  } else {
    // Joint: the calibrated rig's poses give each camera's fixed camera_from_reference.
    std::vector<Member> members;
    for (size_t c = 0; c < rig.cameras.size(); ++c) {
      const RigCamera& cam = calibrated.cameras[c];
      if (!cam.pose || !calibrated.cameras[ref].pose) {
        throw InputError("rig: camera '" + (cam.pose ? calibrated.cameras[ref].name : cam.name) +
                         "' has no pose; joint mode takes the cameras' fixed relation from the rig's poses");
      }
      const Pose& world_from_ref = *calibrated.cameras[ref].pose;
      Member m;
      m.camera = static_cast<int>(c);
      m.cam_from_ref_q = (cam.pose->orientation.conjugate() * world_from_ref.orientation).normalized();
      m.cam_from_ref_t = cam.pose->camFromWorld(world_from_ref.position);
      m.obs = per_camera[c];
      members.push_back(m);
    }
    const bool from_initial = !options.use_prior || !rig.cameras[ref].pose;
    Pose start = rig.cameras[ref].pose.value_or(Pose());
    if (from_initial) {
      // Start from the camera that sees the most landmarks.
      size_t best = 0;
      for (size_t c = 1; c < members.size(); ++c)
        if (members[c].obs.size() > members[best].obs.size()) best = c;
      const Pose world_from_cam = initialPose(rig.cameras[best], members[best].obs, options);
      // world_from_ref = world_from_cam * cam_from_ref
      start.orientation = (world_from_cam.orientation * members[best].cam_from_ref_q).normalized();
      start.position = world_from_cam.worldFromCam(members[best].cam_from_ref_t);
    }
    const GroupSolution sol = solveGroup(rig, members, start, options, "rig (joint)", false);
    for (const Member& m : members) {
      // world_from_cam = world_from_ref * ref_from_cam
      Pose pose;
      const Eigen::Quaterniond ref_from_cam_q = m.cam_from_ref_q.conjugate();
      pose.orientation = (sol.world_from_ref.orientation * ref_from_cam_q).normalized();
      pose.position = sol.world_from_ref.worldFromCam(-(ref_from_cam_q * m.cam_from_ref_t));
      result.rig.cameras[m.camera].pose = pose;
      result.cameras.push_back(fitOf(rig.cameras[m.camera].name, sol));
      result.cameras.back().from_initial_pose = from_initial;
    }
    result.residuals = sol.residuals;
    result.iterations = sol.iterations;
    result.converged = sol.converged;
    // Beside the joint pose, each camera on its own (from the joint pose): how far the
    // landmarks would move the relation the joint pose keeps.
    std::string unchecked;
    for (size_t c = 0; c < rig.cameras.size() && unchecked.empty(); ++c) {
      try {
        const GroupSolution alone = solveAlone(rig, c, per_camera[c], *result.rig.cameras[c].pose, options);
        solo[c] = soloPose(alone, rig.cameras[c].name, options);
      } catch (const InputError& e) {
        unchecked = e.what();
      }
    }
    if (!unchecked.empty() && rig.cameras.size() > 1) {
      std::fill(solo.begin(), solo.end(), std::nullopt);
      result.warnings.push_back({"relation_unchecked",
                                 "the rig's left-right relation is taken on trust: a camera's landmarks alone do "
                                 "not determine its pose (" + unchecked + ")"});
    }
  }
  finish(&result);
  result.relation_changes = relationChanges(calibrated, ref, solo, !options.joint);
  checkFits(result, options);
  const std::vector<PoseWarning> relation_warnings = relationWarnings(result.relation_changes, options);
  result.warnings.insert(result.warnings.end(), relation_warnings.begin(), relation_warnings.end());
  return result;
}

}  // namespace fslab

#include "core/pose/pose_checks.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace fslab {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
// A kept relation is said to disagree with the landmarks beyond this many sigma of the
// solo solves.
constexpr double kDisagreeSigmas = 3.0;
// The range at which a relation's rotation change is turned into depth for the
// messages: about where the floor scene's objects stand.
constexpr double kDepthRangeM = 2.0;
// Outliers listed per camera in a rejection message, worst first.
constexpr size_t kListedOutliers = 5;

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string mmDeg(double m, double deg) { return fixed(m * 1000.0, 1) + " mm and " + fixed(deg, 3) + " deg"; }

// Depth error of a point kDepthRangeM away when the relation turns by `deg` across a
// baseline `baseline_m`: Z = b f / d, so dZ = Z^2 dtheta / b.
std::string depthEffect(double deg, double baseline_m) {
  if (!(baseline_m > 0)) return "";
  const double mm = kDepthRangeM * kDepthRangeM * deg / kRadToDeg / baseline_m * 1000.0;
  return "about " + fixed(mm, 0) + " mm of depth at " + fixed(kDepthRangeM, 0) + " m";
}

// camera position in the reference's frame, and ref_from_camera's rotation.
struct Relation {
  Eigen::Vector3d position_in_ref;
  Eigen::Quaterniond ref_from_cam;
};

Relation relationOf(const Pose& world_from_ref, const Pose& world_from_cam) {
  return {world_from_ref.camFromWorld(world_from_cam.position),
          (world_from_ref.orientation.conjugate() * world_from_cam.orientation).normalized()};
}

bool beyondTolerance(const RelationChange& c, const PoseOptions& o) {
  return c.translation_m > o.relation_tolerance_m || c.rotation_deg > o.relation_tolerance_deg;
}

bool beyondNoise(const RelationChange& c) {
  return c.translation_m > kDisagreeSigmas * c.translation_sigma_m ||
         c.rotation_deg > kDisagreeSigmas * c.rotation_sigma_deg;
}

std::string toleranceText(const PoseOptions& o) {
  return fixed(o.relation_tolerance_m * 1000.0, 1) + " mm / " + fixed(o.relation_tolerance_deg, 3) + " deg";
}

// "camera 'left' keeps 0 of 24 observations as inliers (within 3 px; 4 needed), rms
// 24.31 px over all of them (bound 3 px); worst: L3 30.1 px, ..."
std::string describeFit(const CameraFit& f, const PoseResult& r, const PoseOptions& o) {
  std::ostringstream s;
  s << "camera '" << f.camera << "' ";
  if (f.observations == 0) {
    s << "has no observations (" << o.min_landmarks << " inliers needed)";
    return s.str();
  }
  s << "keeps " << f.inliers << " of " << f.observations << " observations as inliers (within "
    << fixed(o.outlier_px, 1) << " px; " << o.min_landmarks << " needed), rms " << fixed(f.rms_all_px, 2)
    << " px over all of them (bound " << fixed(o.max_rms_px, 1) << " px)";
  if (f.outside_view > 0) s << ", " << f.outside_view << " outside its view";
  std::vector<const LandmarkResidual*> outliers;
  for (const LandmarkResidual& res : r.residuals)
    if (res.camera == f.camera && res.outlier && res.projects) outliers.push_back(&res);
  std::sort(outliers.begin(), outliers.end(),
            [](const LandmarkResidual* a, const LandmarkResidual* b) { return a->norm_px > b->norm_px; });
  if (!outliers.empty()) {
    s << "; worst:";
    for (size_t i = 0; i < std::min(outliers.size(), kListedOutliers); ++i)
      s << (i ? ", " : " ") << outliers[i]->landmark_id << " " << fixed(outliers[i]->norm_px, 1) << " px";
  }
  return s.str();
}

}  // namespace

bool fitRejected(const CameraFit& f, const PoseOptions& o) {
  return f.inliers < o.min_landmarks || f.rms_all_px > o.max_rms_px;
}

bool relationWarns(const RelationChange& c, const PoseOptions& o) {
  return beyondTolerance(c, o) && (c.applied || beyondNoise(c));
}

CameraFit cameraFit(const std::string& camera, const std::vector<LandmarkResidual>& residuals) {
  CameraFit fit;
  fit.camera = camera;
  double sum2 = 0.0, sum2_all = 0.0;
  int projecting = 0;
  for (const LandmarkResidual& r : residuals) {
    if (r.camera != camera) continue;
    ++fit.observations;
    if (!r.projects) {
      ++fit.outside_view;
      continue;
    }
    ++projecting;
    sum2_all += r.norm_px * r.norm_px;
    if (!r.outlier) {
      ++fit.inliers;
      sum2 += r.norm_px * r.norm_px;
    }
  }
  fit.rms_px = fit.inliers > 0 ? std::sqrt(sum2 / fit.inliers) : 0.0;
  fit.rms_all_px = projecting > 0 ? std::sqrt(sum2_all / projecting) : 0.0;
  return fit;
}

double residualNoisePx(const std::vector<LandmarkResidual>& residuals, const std::string& camera) {
  double sum2 = 0.0;
  int n = 0;
  for (const LandmarkResidual& r : residuals) {
    if (r.camera != camera || r.outlier) continue;
    sum2 += r.norm_px * r.norm_px;
    ++n;
  }
  return n >= 4 ? std::sqrt(sum2 / (2.0 * n - 6.0)) : 0.0;
}

std::vector<RelationChange> relationChanges(const Rig& calibrated, int reference,
                                            const std::vector<std::optional<SoloPose>>& solo,
                                            bool applied) {
  std::vector<RelationChange> out;
  const RigCamera& ref = calibrated.cameras[reference];
  if (!ref.pose || !solo[reference]) return out;
  const SoloPose& ref_solo = *solo[reference];
  for (size_t c = 0; c < calibrated.cameras.size(); ++c) {
    const RigCamera& cam = calibrated.cameras[c];
    if (static_cast<int>(c) == reference || !cam.pose || !solo[c]) continue;
    const Relation before = relationOf(*ref.pose, *cam.pose);
    const Relation after = relationOf(ref_solo.world_from_cam, solo[c]->world_from_cam);
    RelationChange change;
    change.camera = cam.name;
    change.reference = ref.name;
    change.translation_m = (after.position_in_ref - before.position_in_ref).norm();
    change.rotation_deg = before.ref_from_cam.angularDistance(after.ref_from_cam) * kRadToDeg;
    // d(position_in_ref) = R_ref^T (dp_cam - dp_ref) - [dtheta_ref]x position_in_ref.
    const double turn_m = ref_solo.orientation_sigma_deg / kRadToDeg * after.position_in_ref.norm();
    change.translation_sigma_m = std::sqrt(solo[c]->position_sigma_m * solo[c]->position_sigma_m +
                                           ref_solo.position_sigma_m * ref_solo.position_sigma_m + turn_m * turn_m);
    change.rotation_sigma_deg = std::hypot(solo[c]->orientation_sigma_deg, ref_solo.orientation_sigma_deg);
    change.baseline_m = before.position_in_ref.norm();
    change.applied = applied;
    out.push_back(change);
  }
  return out;
}

std::vector<PoseWarning> relationWarnings(const std::vector<RelationChange>& changes,
                                          const PoseOptions& options) {
  std::vector<PoseWarning> out;
  for (const RelationChange& c : changes) {
    if (!relationWarns(c, options)) continue;
    const std::string sigma = mmDeg(c.translation_sigma_m, c.rotation_sigma_deg);
    const std::string effect = depthEffect(c.rotation_deg, c.baseline_m);
    const std::string hang = "Heights hang on this relation" + (effect.empty() ? "" : " (" + effect + ")");
    if (c.applied) {
      out.push_back(
          {"relation_changed",
           "the independent solves moved '" + c.camera + "' relative to '" + c.reference + "' by " +
               mmDeg(c.translation_m, c.rotation_deg) + " from the rig's relation (more than the " +
               toleranceText(options) + " a stereo calibration is taken to be good to; the solves' own 1 sigma: " +
               sigma + "). " + hang + ". If it comes from a stereo calibration, " +
               (beyondNoise(c) ? "the landmarks disagree with it beyond their noise: check the landmarks, "
                                 "or recalibrate the rig"
                               : "it is within the landmarks' noise: solve jointly to keep the calibration's "
                                 "relation")});
    } else {
      out.push_back({"relation_disagrees",
                     "the landmarks disagree with the rig's left-right relation: solved on its own, '" + c.camera +
                         "' sits " + mmDeg(c.translation_m, c.rotation_deg) + " from where the relation puts it (" +
                         "tolerance " + toleranceText(options) + "; " + fixed(kDisagreeSigmas, 0) +
                         " sigma of those solves: " +
                         mmDeg(kDisagreeSigmas * c.translation_sigma_m, kDisagreeSigmas * c.rotation_sigma_deg) +
                         "). The joint pose keeps the relation. " + hang + ": if the landmarks are right, "
                         "recalibrate the rig"});
    }
  }
  return out;
}

void checkFits(const PoseResult& result, const PoseOptions& options) {
  std::vector<const CameraFit*> failing;
  for (const CameraFit& f : result.cameras)
    if (fitRejected(f, options)) failing.push_back(&f);
  if (failing.empty()) return;
  std::ostringstream s;
  s << (options.joint ? "rig (joint)" : "pose") << ": rejected: ";
  for (size_t i = 0; i < failing.size(); ++i) s << (i ? "; " : "") << describeFit(*failing[i], result, options);
  for (const CameraFit& f : result.cameras) {
    if (fitRejected(f, options)) continue;
    s << "; camera '" << f.camera << "': " << f.inliers << " of " << f.observations << " inliers, rms "
      << fixed(f.rms_all_px, 2) << " px";
  }
  s << ". ";
  if (options.joint) {
    bool fewer = false;
    for (const CameraFit* f : failing) fewer = fewer || f->observations < options.min_landmarks;
    if (fewer) {
      s << "Each camera needs at least " << options.min_landmarks
        << " observed landmarks to check the rig's relation; observe more. ";
    }
    s << "One pose of the rig does not fit all its cameras, so the rig's left-right relation does not fit "
         "the landmarks";
    for (const RelationChange& c : result.relation_changes) {
      s << " (solved on its own, '" << c.camera << "' sits " << mmDeg(c.translation_m, c.rotation_deg)
        << " from where the relation puts it)";
    }
    s << ": recalibrate the rig, or solve each camera on its own (independent mode, --independent)";
  } else {
    s << "The pose does not fit these observations: check them (a marker mis-detected or mis-picked, a landmark "
         "whose position is wrong) and the camera's calibration, or allow more with max_rms_px (--max-rms-px)";
  }
  throw PoseRejected(s.str(), result);
}

}  // namespace fslab

#include "core/calib/calibrate.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Dense>
#include <ceres/rotation.h>

#include "core/calib/bundle.h"
#include "core/calib/init.h"
#include "core/calib/uncertainty.h"
#include "core/util/error.h"

namespace fslab {
namespace {

double median(std::vector<double> v) {
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  return v[mid];
}

struct ViewStats {
  double rms = 0.0, max = 0.0;
};

ViewStats stats(const std::vector<Eigen::Vector2d>& res) {
  ViewStats s;
  for (const auto& r : res) {
    const double n2 = r.allFinite() ? r.squaredNorm() : HUGE_VAL;
    s.rms += n2;
    s.max = std::max(s.max, std::sqrt(n2));
  }
  s.rms = std::sqrt(s.rms / std::max<size_t>(1, res.size()));
  return s;
}

// The model's starting parameters from an equidistant fit [f, f, cx, cy]: each model is
// set to a member of its family that agrees with theta -> f theta to first order.
std::vector<double> startFromEquidistant(ModelType type, const std::vector<double>& e,
                                         int poly_terms) {
  std::vector<double> p = e;
  switch (type) {
    case ModelType::kPolynomial:
      p.push_back(1.0);
      for (int i = 1; i < poly_terms; ++i) p.push_back(0.0);
      break;
    case ModelType::kKannalaBrandt:
      p.insert(p.end(), {0.0, 0.0, 0.0, 0.0});
      break;
    case ModelType::kDoubleSphere:  // xi = 0, alpha = 0.5: stereographic with focal f
      p.insert(p.end(), {0.0, 0.5});
      break;
    case ModelType::kEucm:  // alpha = 0.5, beta = 1: the same
      p.insert(p.end(), {0.5, 1.0});
      break;
    case ModelType::kMei:  // xi = 1: x / (z + |p|) = tan(theta / 2), so focal 2 f
      p[0] *= 2.0, p[1] *= 2.0;
      p.insert(p.end(), {1.0, 0.0, 0.0, 0.0, 0.0});
      break;
    case ModelType::kEquidistant:
    case ModelType::kEquisolid:
    case ModelType::kStereographic:
    case ModelType::kOrthographic:
    case ModelType::kOcam:  // not calibrated (CalibOptions::check)
      break;
  }
  return p;
}

// A polynomial g = theta (1 + c2 theta + ... + cn theta^(n-1)) fitted (least squares on
// a grid up to max_theta) to a kannala_brandt curve; exact for n = 9.
std::vector<double> polynomialFromKb(const std::vector<double>& kb, int n, double max_theta) {
  std::vector<double> p(kb.begin(), kb.begin() + 4);
  std::vector<double> c(n, 0.0);
  c[0] = 1.0;
  if (n >= 9) {
    c[2] = kb[4], c[4] = kb[5], c[6] = kb[6], c[8] = kb[7];
  } else if (n > 1) {
    const int samples = 64;
    Eigen::MatrixXd A(samples, n - 1);
    Eigen::VectorXd b(samples);
    for (int s = 0; s < samples; ++s) {
      const double t = max_theta * (s + 1) / samples, t2 = t * t;
      const double g = t * (1 + t2 * (kb[4] + t2 * (kb[5] + t2 * (kb[6] + t2 * kb[7]))));
      for (int i = 1; i < n; ++i) A(s, i - 1) = std::pow(t, i + 1);
      b(s) = g - t;
    }
    const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
    for (int i = 1; i < n; ++i) c[i] = x(i - 1);
  }
  p.insert(p.end(), c.begin(), c.end());
  return p;
}

// The largest incidence angle of a board corner over the views.
double maxObservedTheta(const std::vector<PoseVec>& poses, const std::vector<const BoardObservation*>& obs) {
  double best = 0.0;
  for (size_t v = 0; v < obs.size(); ++v) {
    double R[9];
    ceres::AngleAxisToRotationMatrix(poses[v].data(), R);
    const Eigen::Map<const Eigen::Matrix3d> Rm(R);
    const Eigen::Vector3d t(poses[v][3], poses[v][4], poses[v][5]);
    for (const auto& X : obs[v]->board_points) {
      const Eigen::Vector3d p = Rm * X + t;
      best = std::max(best, std::atan2(p.head<2>().norm(), p.z()));
    }
  }
  return best;
}

// The board pose of one observation with the intrinsics fixed, started from the pose the
// back-projected rays give.
PoseVec poseWithModelFixed(ModelType type, const std::vector<double>& intr, const BoardObservation& o) {
  CameraModel model = modelFromParams(type, intr);
  model.max_fov_deg = 359.0;  // the model's own domain
  std::vector<PoseVec> p(1, PoseVec{0, 0, 0, 0, 0, 1});
  std::vector<Eigen::Vector3d> rays(o.pixels.size());
  bool all_rays = true;
  for (size_t k = 0; k < o.pixels.size(); ++k) all_rays &= model.unproject(o.pixels[k], &rays[k]);
  if (all_rays) {
    if (auto start = poseFromRays(o.board_points, rays)) p[0] = *start;
  }
  std::vector<double> in = intr;
  SolveSettings s;
  s.max_iterations = 50;
  solveMono(type, &in, &p, {&o}, s, /*fix_intrinsics=*/true);
  return p[0];
}

struct CameraFit {
  std::vector<double> intr;
  std::vector<PoseVec> poses;               // per entry of `used`
  std::vector<int> used;                    // view indices in the fit
  std::vector<int> dropped;                 // outlier view indices
  double rms = 0.0;
};

class Calibrator {
 public:
  Calibrator(const CalibData& d, const CalibOptions& o) : data_(d), opt_(o) {}

  CameraFit fitCamera(int cam) {
    const std::string& name = data_.camera_names[cam];
    CameraFit fit;
    for (int v = 0; v < static_cast<int>(data_.views.size()); ++v) {
      const BoardObservation& o = data_.views[v].cameras[cam];
      if (static_cast<int>(o.pixels.size()) >= opt_.min_points_per_view) fit.used.push_back(v);
    }
    checkViewCount(name, static_cast<int>(fit.used.size()));
    const Eigen::Vector2i size = data_.image_size[cam];
    const Eigen::Vector2d centre = data_.centre_guess[cam].value_or(
        Eigen::Vector2d(0.5 * (size.x() - 1), 0.5 * (size.y() - 1)));

    std::vector<const BoardObservation*> obs = observations(cam, fit.used);
    EquidistantStart start = initEquidistant(obs, size, centre);
    checkTilt(name, start.poses);
    fit.intr = start.intrinsics;
    fit.poses = start.poses;
    fit.rms = solveMono(ModelType::kEquidistant, &fit.intr, &fit.poses, obs,
                        settings("fit " + name + " equidistant"));

    for (int round = 0;; ++round) {
      fitModel(name, obs, &fit);
      if (!opt_.drop_outliers || round >= opt_.max_drop_rounds) break;
      std::vector<double> rms;
      for (size_t i = 0; i < obs.size(); ++i) {
        rms.push_back(stats(residuals(opt_.model, fit.intr, fit.poses[i], *obs[i])).rms);
      }
      const double limit = std::max(opt_.outlier_factor * median(rms), opt_.outlier_min_px);
      std::vector<int> keep_idx;
      for (size_t i = 0; i < obs.size(); ++i) {
        if (rms[i] > limit) {
          fit.dropped.push_back(fit.used[i]);
        } else {
          keep_idx.push_back(static_cast<int>(i));
        }
      }
      if (keep_idx.size() == obs.size()) break;
      std::vector<int> used;
      std::vector<PoseVec> poses;
      for (int i : keep_idx) used.push_back(fit.used[i]), poses.push_back(fit.poses[i]);
      fit.used = used, fit.poses = poses;
      checkViewCount(name, static_cast<int>(fit.used.size()));
      obs = observations(cam, fit.used);
    }
    return fit;
  }

  // Joint solve of both cameras and right_from_left from the single-camera fits; fills
  // `result` (stereo rms, R, T, stereo outliers) and updates `fits` (the joint intrinsics,
  // each camera's board poses). Pairs that fit the relation much worse than each camera
  // fits them alone are split into two single-camera views and the solve repeated.
  void fitStereo(std::array<CameraFit, 2>& fits, CalibResult* result) {
    const std::array<CameraFit, 2> single = fits;
    for (int c = 0; c < 2; ++c) {
      slot_[c].assign(data_.views.size(), -1);
      for (size_t i = 0; i < fits[c].used.size(); ++i) slot_[c][fits[c].used[i]] = static_cast<int>(i);
      tied_rms_[c].assign(data_.views.size(), 0.0);
    }
    split_.assign(data_.views.size(), false);
    keep_intrinsics_ = opt_.stereo_fix_intrinsics;
    for (int round = 0;; ++round) {
      fits = single;
      solvePairs(fits);
      if (!opt_.drop_outliers || round >= opt_.max_drop_rounds) break;
      bool more = false;
      for (size_t v = 0; v < data_.views.size(); ++v) {
        if (split_[v] || slot_[0][v] < 0 || slot_[1][v] < 0) continue;
        double stereo_ss[2], single_ss = 0.0;
        int n = 0;
        for (int c = 0; c < 2; ++c) {
          const BoardObservation& o = data_.views[v].cameras[c];
          const int s = slot_[c][v];
          stereo_ss[c] = sumOfSquares(residuals(opt_.model, fits[c].intr, fits[c].poses[s], o));
          single_ss += sumOfSquares(residuals(opt_.model, single[c].intr, single[c].poses[s], o));
          n += static_cast<int>(o.pixels.size());
        }
        const double stereo_rms = std::sqrt((stereo_ss[0] + stereo_ss[1]) / n);
        const double single_rms = std::sqrt(single_ss / n);
        if (stereo_rms > opt_.stereo_outlier_factor * single_rms && stereo_rms > opt_.stereo_outlier_min_px) {
          split_[v] = true;
          more = true;
          for (int c = 0; c < 2; ++c) {
            tied_rms_[c][v] = std::sqrt(stereo_ss[c] / data_.views[v].cameras[c].pixels.size());
          }
          result->stereo_outliers.push_back(data_.views[v].name);
        }
      }
      if (!more) break;
      keep_intrinsics_ |= opt_.keep_intrinsics_if_unsynchronised;
    }
    result->stereo_rms_px = stereo_.rms;
    result->stereo_intrinsics_refined = !keep_intrinsics_;
    if (keep_intrinsics_ && !opt_.stereo_fix_intrinsics) {
      result->warnings.push_back(
          "stereo: each camera keeps its own intrinsics (" + std::to_string(result->stereo_outliers.size()) +
          " pair(s) were not exposed at the same instant, so the pairs kept are not exact either; the stereo "
          "solve found the relation and the board poses only)");
    }
    double R[9];
    ceres::AngleAxisToRotationMatrix(stereo_.right_from_left.data(), R);
    result->R = Eigen::Map<const Eigen::Matrix3d>(R);
    result->T = Eigen::Vector3d(stereo_.right_from_left[3], stereo_.right_from_left[4], stereo_.right_from_left[5]);
  }

  bool stereoOutlier(int view) const { return view < static_cast<int>(split_.size()) && split_[view]; }
  double tiedRms(int camera, int view) const { return tied_rms_[camera][view]; }

  // The covariance of each camera's intrinsics in the final solution: the stereo problem's
  // where it refined them, else the camera's own fit's (`single`).
  IntrinsicsCovariance covariance(int cam, const std::array<CameraFit, 2>& single) const {
    if (data_.num_cameras == 2 && !keep_intrinsics_) {
      IntrinsicsCovariance c = stereoCovariance(opt_.model, stereo_.intr, stereo_.left_from_board,
                                                stereo_.right_from_left, stereo_.obs_left, stereo_.obs_right);
      c.cameras = {c.cameras[cam]};
      return c;
    }
    return monoCovariance(opt_.model, single[cam].intr, single[cam].poses, observations(cam, single[cam].used));
  }

  std::vector<const BoardObservation*> observations(int cam, const std::vector<int>& views) const {
    std::vector<const BoardObservation*> obs;
    for (int v : views) obs.push_back(&data_.views[v].cameras[cam]);
    return obs;
  }

  SolveSettings settings(const std::string& stage) const {
    SolveSettings s;
    s.stage = stage;
    s.max_iterations = opt_.max_iterations;
    s.function_tolerance = opt_.function_tolerance;
    s.progress = opt_.progress;
    s.cancel = opt_.cancel;
    return s;
  }

 private:
  // The stereo problem as last solved: one entry per view, or two (left only, right only)
  // for a stereo outlier pair.
  struct StereoSolution {
    std::array<std::vector<double>, 2> intr;
    std::vector<PoseVec> left_from_board;
    PoseVec right_from_left{};
    std::vector<const BoardObservation*> obs_left, obs_right;
    double rms = 0.0;
  };

  static double sumOfSquares(const std::vector<Eigen::Vector2d>& res) {
    double ss = 0.0;
    for (const auto& r : res) ss += r.allFinite() ? r.squaredNorm() : HUGE_VAL;
    return ss;
  }

  void solvePairs(std::array<CameraFit, 2>& fits) {
    struct Entry {
      int view;
      std::array<int, 2> slot;  // index into fits[c].used, or -1
    };
    std::vector<Entry> entries;
    std::vector<double> om[3], tr[3];
    for (int v = 0; v < static_cast<int>(data_.views.size()); ++v) {
      const int s0 = slot_[0][v], s1 = slot_[1][v];
      if (s0 < 0 && s1 < 0) continue;
      if (split_[v] && s0 >= 0 && s1 >= 0) {
        entries.push_back({v, {s0, -1}});
        entries.push_back({v, {-1, s1}});
        continue;
      }
      entries.push_back({v, {s0, s1}});
      if (s0 < 0 || s1 < 0) continue;
      // right_from_left = right_from_board * board_from_left (OpenCV's per-view R_ref, T_ref)
      const PoseVec rel = compose(fits[1].poses[s1], inverse(fits[0].poses[s0]));
      for (int k = 0; k < 3; ++k) om[k].push_back(rel[k]), tr[k].push_back(rel[3 + k]);
    }
    if (om[0].empty()) {
      throw InputError(std::count(split_.begin(), split_.end(), true) > 0
                           ? "stereo calibration: every view seen by both cameras fits the stereo relation far "
                             "worse than each camera alone (the cameras were not exposed at the same instant); "
                             "take the views with the board still"
                           : "stereo calibration: no view shows the board in both cameras");
    }
    StereoSolution& sol = stereo_;
    for (int k = 0; k < 3; ++k) sol.right_from_left[k] = median(om[k]), sol.right_from_left[3 + k] = median(tr[k]);
    sol.left_from_board.clear(), sol.obs_left.clear(), sol.obs_right.clear();
    for (const Entry& e : entries) {
      sol.obs_left.push_back(e.slot[0] >= 0 ? &data_.views[e.view].cameras[0] : nullptr);
      sol.obs_right.push_back(e.slot[1] >= 0 ? &data_.views[e.view].cameras[1] : nullptr);
      sol.left_from_board.push_back(e.slot[0] >= 0 ? fits[0].poses[e.slot[0]]
                                                   : compose(inverse(sol.right_from_left), fits[1].poses[e.slot[1]]));
    }
    sol.intr = {fits[0].intr, fits[1].intr};
    sol.rms = solveStereo(opt_.model, &sol.intr, &sol.left_from_board, &sol.right_from_left, sol.obs_left,
                          sol.obs_right, settings("stereo"), keep_intrinsics_);
    for (int c = 0; c < 2; ++c) {
      fits[c].intr = sol.intr[c];
      for (size_t i = 0; i < entries.size(); ++i) {
        const int s = entries[i].slot[c];
        if (s >= 0) {
          fits[c].poses[s] = c == 0 ? sol.left_from_board[i] : compose(sol.right_from_left, sol.left_from_board[i]);
        }
      }
    }
  }

  void checkViewCount(const std::string& name, int n) const {
    if (n < opt_.min_views) {
      std::ostringstream msg;
      msg << "calibration of the " << name << " camera: " << n << " usable view(s) of the board ("
          << "with at least " << opt_.min_points_per_view << " corners); at least " << opt_.min_views
          << " views of the board at different tilts are needed";
      throw InputError(msg.str());
    }
  }

  void checkTilt(const std::string& name, const std::vector<PoseVec>& poses) const {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : poses) mean += boardNormal(p);
    mean.normalize();
    double spread = 0.0;
    for (const auto& p : poses) {
      spread = std::max(spread, std::acos(std::clamp(boardNormal(p).dot(mean), -1.0, 1.0)));
    }
    spread *= 180.0 / M_PI;
    if (spread < opt_.min_tilt_spread_deg) {
      std::ostringstream msg;
      msg.precision(2);
      msg << std::fixed << "calibration of the " << name << " camera: the board's orientation "
          << "varies by only " << spread << " deg over the views (at least "
          << opt_.min_tilt_spread_deg << " deg needed): the focal length cannot be told from "
          << "the distance; tilt the board in several directions";
      throw InputError(msg.str());
    }
  }

  void fitModel(const std::string& name, const std::vector<const BoardObservation*>& obs,
                CameraFit* fit) {
    const std::vector<double> equi(fit->intr.begin(), fit->intr.begin() + 4);
    const std::string stage = "fit " + name + " " + std::string(modelTypeName(opt_.model));
    if (opt_.model == ModelType::kPolynomial && fit->intr.size() != 4u + opt_.polynomial_terms) {
      // Through kannala_brandt, so that 9 terms start from (and end at least as good as)
      // the kannala_brandt optimum.
      std::vector<double> kb = startFromEquidistant(ModelType::kKannalaBrandt, equi, 0);
      solveMono(ModelType::kKannalaBrandt, &kb, &fit->poses, obs, settings(stage + " (kb start)"));
      const double max_theta = maxObservedTheta(fit->poses, obs);
      fit->intr = polynomialFromKb(kb, opt_.polynomial_terms, max_theta);
    } else if (fit->intr.size() == 4 && opt_.model != ModelType::kEquidistant) {
      fit->intr = startFromEquidistant(opt_.model, equi, opt_.polynomial_terms);
    }
    fit->rms = solveMono(opt_.model, &fit->intr, &fit->poses, obs, settings(stage));
  }

  const CalibData& data_;
  const CalibOptions& opt_;
  std::array<std::vector<int>, 2> slot_;        // view -> index into the fit's used views, or -1
  std::vector<bool> split_;                     // stereo outlier pairs
  bool keep_intrinsics_ = false;                // the stereo solve keeps the single-camera intrinsics
  std::array<std::vector<double>, 2> tied_rms_; // their rms when found, per camera
  StereoSolution stereo_;
};

CameraModel finishModel(ModelType type, const std::vector<double>& intr, const Eigen::Vector2i& size) {
  CameraModel m = modelFromParams(type, intr);
  m.max_fov_deg = 359.0;  // the model's own domain, then what the image shows
  m.validate();
  m.max_fov_deg = std::min(359.0, 2.0 * maxThetaInImage(m, size.x(), size.y()) * 180.0 / M_PI);
  return m;
}

}  // namespace

void CalibOptions::check() const {
  if (model == ModelType::kOcam) {
    throw InputError("model: ocam is imported from OCamCalib files (fslab-cli convert), not "
                     "calibrated here");
  }
  if (polynomial_terms < 1 || polynomial_terms > 9) {
    throw InputError("polynomial_terms: must be 1..9, got " + std::to_string(polynomial_terms));
  }
  if (min_views < 2) throw InputError("min_views: must be >= 2");
  if (min_points_per_view < 4) throw InputError("min_points_per_view: must be >= 4");
  if (!(outlier_factor > 1.0)) throw InputError("outlier_factor: must be > 1");
  if (!(stereo_outlier_factor > 1.0)) throw InputError("stereo_outlier_factor: must be > 1");
  if (!(stereo_outlier_min_px >= 0.0)) throw InputError("stereo_outlier_min_px: must be >= 0");
  if (max_iterations < 1) throw InputError("max_iterations: must be >= 1");
}

bool projectBoardPoint(const CameraModel& model, const std::array<double, 6>& pose,
                       const Eigen::Vector3d& X, Eigen::Vector2d* pixel) {
  BoardObservation o;
  o.board_points = {X};
  o.pixels = {Eigen::Vector2d::Zero()};
  const Eigen::Vector2d r = residuals(model.type, paramsFromModel(model), pose, o)[0];
  *pixel = r;
  return r.allFinite();
}

CalibResult calibrate(const CalibData& data, const CalibOptions& opt) {
  opt.check();
  if (data.num_cameras != 1 && data.num_cameras != 2) {
    throw InputError("calibration: num_cameras must be 1 or 2");
  }
  for (const CalibView& v : data.views) {
    for (int c = 0; c < data.num_cameras; ++c) {
      const BoardObservation& o = v.cameras[c];
      if (o.board_points.size() != o.pixels.size()) {
        throw InputError("calibration: view " + v.name + ": " + std::to_string(o.pixels.size()) +
                         " pixels but " + std::to_string(o.board_points.size()) + " board points");
      }
      for (const auto& X : o.board_points) {
        if (std::fabs(X.z()) > 1e-9) {
          throw InputError("calibration: view " + v.name + ": board points must be planar with z = 0");
        }
      }
    }
  }
  for (int c = 0; c < data.num_cameras; ++c) {
    if (data.image_size[c].minCoeff() <= 0) {
      throw InputError("calibration: image size of the " + data.camera_names[c] +
                       " camera is not set");
    }
  }

  Calibrator cal(data, opt);
  std::array<CameraFit, 2> fits;
  CalibResult result;
  result.camera_names = data.camera_names;
  for (int c = 0; c < data.num_cameras; ++c) fits[c] = cal.fitCamera(c);
  const std::array<CameraFit, 2> single = fits;
  if (data.num_cameras == 2) cal.fitStereo(fits, &result);

  result.cameras.resize(data.num_cameras);
  for (int c = 0; c < data.num_cameras; ++c) {
    CameraCalibration& cc = result.cameras[c];
    cc.image_size = data.image_size[c];
    cc.model = finishModel(opt.model, fits[c].intr, cc.image_size);
    cc.single_model = finishModel(opt.model, single[c].intr, cc.image_size);
    cc.single_rms_px = single[c].rms;
    cc.views_used = static_cast<int>(fits[c].used.size());
    cc.board_poses = fits[c].poses;
    // Residuals of every observation: fitted views with their pose, dropped views with a
    // pose fitted to the intrinsics alone.
    std::vector<std::pair<int, bool>> all;  // view, dropped
    for (int v : fits[c].used) all.push_back({v, false});
    for (int v : fits[c].dropped) all.push_back({v, true});
    double ss = 0.0;
    int corners = 0;
    for (size_t i = 0; i < all.size(); ++i) {
      const auto [v, dropped] = all[i];
      const BoardObservation& o = data.views[v].cameras[c];
      ViewResidual vr;
      vr.view = data.views[v].name;
      vr.camera = c;
      vr.dropped = dropped;
      vr.residuals = residuals(opt.model, fits[c].intr,
                               dropped ? poseWithModelFixed(opt.model, fits[c].intr, o) : fits[c].poses[i], o);
      vr.single_rms_px = stats(residuals(opt.model, single[c].intr,
                                         dropped ? poseWithModelFixed(opt.model, single[c].intr, o) : single[c].poses[i],
                                         o)).rms;
      vr.stereo_outlier = cal.stereoOutlier(v);
      if (vr.stereo_outlier) vr.tied_rms_px = cal.tiedRms(c, v);
      vr.corner_ids = o.corner_ids;
      const ViewStats st = stats(vr.residuals);
      vr.rms_px = st.rms, vr.max_px = st.max;
      if (dropped) {
        result.dropped_views.push_back(data.views[v].name + " (" + data.camera_names[c] + ")");
      } else {
        for (const auto& r : vr.residuals) ss += r.allFinite() ? r.squaredNorm() : HUGE_VAL;
        corners += static_cast<int>(o.pixels.size());
      }
      result.views.push_back(std::move(vr));
    }
    cc.rms_px = std::sqrt(ss / std::max(1, corners));

    const std::vector<const BoardObservation*> obs = cal.observations(c, fits[c].used);
    if (opt.uncertainty) {
      try {
        const IntrinsicsCovariance cov = cal.covariance(c, single);
        cc.uncertainty = projectionUncertainty(cc.model, cc.image_size, cov.cameras[0], cov.noise_px,
                                               maxObservedTheta(fits[c].poses, obs));
      } catch (const InputError& e) {
        result.warnings.push_back(data.camera_names[c] + ": no projection uncertainty: " + e.what());
      }
    }
    if (opt.cross_validate) {
      cc.cross_validation = crossValidate(opt.model, single[c].intr, single[c].poses, obs,
                                          cal.settings("cross-validation " + data.camera_names[c]));
    }
  }
  return result;
}

Rig CalibResult::toRig() const {
  Rig rig;
  for (size_t c = 0; c < cameras.size(); ++c) {
    RigCamera cam;
    cam.name = camera_names[c];
    cam.width = cameras[c].image_size.x();
    cam.height = cameras[c].image_size.y();
    cam.model = cameras[c].model;
    Pose pose;  // world = left camera frame
    if (c == 1 && R && T) {
      pose.orientation = Eigen::Quaterniond(R->transpose()).normalized();
      pose.position = -(R->transpose() * *T);
    }
    cam.pose = pose;
    rig.cameras.push_back(std::move(cam));
  }
  return rig;
}

}  // namespace fslab

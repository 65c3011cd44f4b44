#include "core/calib/bundle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <Eigen/Dense>

#include "core/util/error.h"

namespace fslab {

std::vector<double> paramsFromModel(const CameraModel& m) {
  if (m.type == ModelType::kOcam) {
    throw InputError("model ocam: imported from OCamCalib files only, not calibrated here");
  }
  return modelParams(m);
}

std::vector<int> constantParams(ModelType type) {
  if (type == ModelType::kPolynomial) return {4};
  return {};
}
namespace {

constexpr int kMinParams = 4, kMaxParams = 13;

template <typename T>
void transform(const T* pose, const T in[3], T out[3]) {
  ceres::AngleAxisRotatePoint(pose, in, out);
  out[0] += pose[3], out[1] += pose[4], out[2] += pose[5];
}

// One corner seen by the left (or only) camera: residual of intrinsics and cam_from_board.
template <int N>
struct MonoCost {
  ModelType type;
  Eigen::Vector3d board_point;
  Eigen::Vector2d pixel;
  template <typename T>
  bool operator()(const T* intr, const T* pose, T* res) const {
    const T X[3] = {T(board_point.x()), T(board_point.y()), T(board_point.z())};
    T p[3], px[2];
    transform(pose, X, p);
    if (!projectWithParams(type, intr, N, p, px)) return false;
    res[0] = px[0] - T(pixel.x());
    res[1] = px[1] - T(pixel.y());
    return true;
  }
};

// One corner seen by the right camera: through left_from_board and right_from_left.
template <int N>
struct StereoCost {
  ModelType type;
  Eigen::Vector3d board_point;
  Eigen::Vector2d pixel;
  template <typename T>
  bool operator()(const T* intr, const T* pose, const T* stereo, T* res) const {
    const T X[3] = {T(board_point.x()), T(board_point.y()), T(board_point.z())};
    T pl[3], pr[3], px[2];
    transform(pose, X, pl);
    transform(stereo, pl, pr);
    if (!projectWithParams(type, intr, N, pr, px)) return false;
    res[0] = px[0] - T(pixel.x());
    res[1] = px[1] - T(pixel.y());
    return true;
  }
};

template <int N = kMinParams>
ceres::CostFunction* makeMonoCost(int n, ModelType type, const Eigen::Vector3d& X,
                                  const Eigen::Vector2d& px) {
  if constexpr (N > kMaxParams) {
    throw std::logic_error("calibration: unsupported parameter count " + std::to_string(n));
  } else {
    if (n != N) return makeMonoCost<N + 1>(n, type, X, px);
    return new ceres::AutoDiffCostFunction<MonoCost<N>, 2, N, 6>(new MonoCost<N>{type, X, px});
  }
}

template <int N = kMinParams>
ceres::CostFunction* makeStereoCost(int n, ModelType type, const Eigen::Vector3d& X,
                                    const Eigen::Vector2d& px) {
  if constexpr (N > kMaxParams) {
    throw std::logic_error("calibration: unsupported parameter count " + std::to_string(n));
  } else {
    if (n != N) return makeStereoCost<N + 1>(n, type, X, px);
    return new ceres::AutoDiffCostFunction<StereoCost<N>, 2, N, 6, 6>(
        new StereoCost<N>{type, X, px});
  }
}

// Reports progress and honours the cancel flag between iterations.
class Callback : public ceres::IterationCallback {
 public:
  Callback(const SolveSettings& s, int num_points) : s_(s), num_points_(num_points) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    if (s_.cancel && s_.cancel->load()) {
      cancelled_ = true;
      return ceres::SOLVER_ABORT;
    }
    if (s_.progress) {
      s_.progress({s_.stage, it.iteration, std::sqrt(2.0 * it.cost / num_points_)});
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool cancelled() const { return cancelled_; }

 private:
  const SolveSettings& s_;
  int num_points_;
  bool cancelled_ = false;
};

void setIntrinsicsBlock(ceres::Problem* problem, ModelType type, std::vector<double>* intr,
                        bool fix) {
  problem->AddParameterBlock(intr->data(), static_cast<int>(intr->size()));
  if (fix) {
    problem->SetParameterBlockConstant(intr->data());
    return;
  }
  const std::vector<int> constant = constantParams(type);
  if (!constant.empty()) {
    problem->SetManifold(intr->data(),
                         new ceres::SubsetManifold(static_cast<int>(intr->size()), constant));
  }
  // Keep the solution inside the domains CameraModel::validate accepts: fx, fy > 0 and
  // the intervals of the model's numbers (kParams), open ends moved in by 1e-9.
  double* p = intr->data();
  auto bound = [&](int i, double lo, double hi) {
    problem->SetParameterLowerBound(p, i, lo);
    problem->SetParameterUpperBound(p, i, hi);
  };
  constexpr double kInf = std::numeric_limits<double>::max();
  bound(0, 1e-6, kInf), bound(1, 1e-6, kInf);
  const CameraModel m = modelFromParams(type, *intr);  // the lists' lengths
  camera_detail::dispatch(type, [&](auto tag) {
    int i = 4;
    for (const camera_detail::ParamField& f : decltype(tag)::Impl::kParams) {
      if (f.list) {
        i += static_cast<int>((m.*f.list).size());
        continue;
      }
      const camera_detail::Interval& v = f.valid;
      if (v.bounded()) {
        bound(i, v.lo == -HUGE_VAL ? -kInf : v.lo_open ? v.lo + 1e-9 : v.lo,
              v.hi == HUGE_VAL ? kInf : v.hi_open ? v.hi - 1e-9 : v.hi);
      }
      ++i;
    }
  });
}

double run(ceres::Problem* problem, const SolveSettings& s, int num_points) {
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::DENSE_SCHUR;
  opt.max_num_iterations = s.max_iterations;
  opt.function_tolerance = s.function_tolerance;
  opt.gradient_tolerance = 1e-16;
  opt.parameter_tolerance = 1e-16;
  opt.num_threads = 1;
  Callback cb(s, num_points);
  opt.callbacks.push_back(&cb);
  opt.update_state_every_iteration = false;
  ceres::Solver::Summary summary;
  ceres::Solve(opt, problem, &summary);
  if (cb.cancelled()) throw Cancelled();
  if (num_points == 0) return 0.0;
  return std::sqrt(2.0 * summary.final_cost / num_points);
}

// The residual blocks of solveMono's problem; returns the number of corners.
int addMono(ceres::Problem* problem, ModelType type, std::vector<double>* intr, std::vector<PoseVec>* poses,
            const std::vector<const BoardObservation*>& obs) {
  const int n = static_cast<int>(intr->size());
  int num_points = 0;
  for (size_t v = 0; v < obs.size(); ++v) {
    for (size_t k = 0; k < obs[v]->pixels.size(); ++k, ++num_points) {
      problem->AddResidualBlock(makeMonoCost(n, type, obs[v]->board_points[k], obs[v]->pixels[k]), nullptr,
                                intr->data(), (*poses)[v].data());
    }
  }
  return num_points;
}

// The residual blocks of solveStereo's problem; returns the number of corners.
int addStereo(ceres::Problem* problem, ModelType type, std::array<std::vector<double>, 2>* intr,
              std::vector<PoseVec>* poses, PoseVec* stereo, const std::vector<const BoardObservation*>& obs_left,
              const std::vector<const BoardObservation*>& obs_right) {
  const int n = static_cast<int>((*intr)[0].size());
  int num_points = 0;
  for (size_t v = 0; v < poses->size(); ++v) {
    if (const BoardObservation* o = obs_left[v]) {
      for (size_t k = 0; k < o->pixels.size(); ++k, ++num_points) {
        problem->AddResidualBlock(makeMonoCost(n, type, o->board_points[k], o->pixels[k]), nullptr,
                                  (*intr)[0].data(), (*poses)[v].data());
      }
    }
    if (const BoardObservation* o = obs_right[v]) {
      for (size_t k = 0; k < o->pixels.size(); ++k, ++num_points) {
        problem->AddResidualBlock(makeStereoCost(n, type, o->board_points[k], o->pixels[k]), nullptr,
                                  (*intr)[1].data(), (*poses)[v].data(), stereo->data());
      }
    }
  }
  return num_points;
}

// noise^2 (J^T J)^-1 of the problem's free parameters, restricted to `intr` (each block's
// ambient layout; constant entries get zero rows and columns). J^T J is formed densely: a
// calibration has a few hundred parameters.
IntrinsicsCovariance covariance(ceres::Problem* problem, ModelType type, const std::vector<double*>& intr,
                                int intr_size) {
  ceres::Problem::EvaluateOptions eo;
  std::vector<double*> blocks;
  problem->GetParameterBlocks(&blocks);
  eo.parameter_blocks = intr;
  for (double* b : blocks) {
    if (std::find(intr.begin(), intr.end(), b) == intr.end()) eo.parameter_blocks.push_back(b);
  }
  double cost = 0.0;
  std::vector<double> res;
  ceres::CRSMatrix J;
  problem->Evaluate(eo, &cost, &res, nullptr, &J);
  const int P = J.num_cols;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(P, P);
  for (int r = 0; r < J.num_rows; ++r) {
    for (int a = J.rows[r]; a < J.rows[r + 1]; ++a) {
      for (int b = J.rows[r]; b < J.rows[r + 1]; ++b) H(J.cols[a], J.cols[b]) += J.values[a] * J.values[b];
    }
  }
  IntrinsicsCovariance out;
  out.redundancy = J.num_rows - P;
  if (out.redundancy <= 0) throw InputError("calibration: too few corners for an uncertainty estimate");
  out.noise_px = std::sqrt(2.0 * cost / out.redundancy);
  // The intrinsics' tangent columns come first (their order in eo.parameter_blocks).
  const std::vector<int> constant = constantParams(type);
  std::vector<int> free_params;
  for (int i = 0; i < intr_size; ++i) {
    if (std::find(constant.begin(), constant.end(), i) == constant.end()) free_params.push_back(i);
  }
  const int m = static_cast<int>(free_params.size());
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
  const Eigen::MatrixXd X = ldlt.solve(Eigen::MatrixXd::Identity(P, m * static_cast<int>(intr.size())));
  if (ldlt.info() != Eigen::Success || !X.allFinite() || ldlt.vectorD().minCoeff() <= 0.0) {
    throw InputError("calibration: the views do not determine every parameter (J^T J is singular); "
                     "tilt the board more and cover more of the image");
  }
  for (size_t c = 0; c < intr.size(); ++c) {
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(intr_size, intr_size);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) {
        cov(free_params[i], free_params[j]) = out.noise_px * out.noise_px * X(c * m + i, c * m + j);
      }
    }
    out.cameras.push_back(cov);
  }
  return out;
}

}  // namespace

double solveMono(ModelType type, std::vector<double>* intr, std::vector<PoseVec>* poses,
                 const std::vector<const BoardObservation*>& obs, const SolveSettings& settings,
                 bool fix_intrinsics) {
  ceres::Problem problem;
  setIntrinsicsBlock(&problem, type, intr, fix_intrinsics);
  const int num_points = addMono(&problem, type, intr, poses, obs);
  return run(&problem, settings, num_points);
}

double solveStereo(ModelType type, std::array<std::vector<double>, 2>* intr,
                   std::vector<PoseVec>* poses, PoseVec* stereo,
                   const std::vector<const BoardObservation*>& obs_left,
                   const std::vector<const BoardObservation*>& obs_right,
                   const SolveSettings& settings, bool fix_intrinsics) {
  ceres::Problem problem;
  for (auto& in : *intr) setIntrinsicsBlock(&problem, type, &in, fix_intrinsics);
  const int num_points = addStereo(&problem, type, intr, poses, stereo, obs_left, obs_right);
  return run(&problem, settings, num_points);
}

IntrinsicsCovariance monoCovariance(ModelType type, const std::vector<double>& intrinsics,
                                    const std::vector<PoseVec>& poses,
                                    const std::vector<const BoardObservation*>& obs) {
  std::vector<double> intr = intrinsics;
  std::vector<PoseVec> p = poses;
  ceres::Problem problem;
  setIntrinsicsBlock(&problem, type, &intr, false);
  addMono(&problem, type, &intr, &p, obs);
  return covariance(&problem, type, {intr.data()}, static_cast<int>(intr.size()));
}

IntrinsicsCovariance stereoCovariance(ModelType type, const std::array<std::vector<double>, 2>& intrinsics,
                                      const std::vector<PoseVec>& left_from_board,
                                      const PoseVec& right_from_left,
                                      const std::vector<const BoardObservation*>& obs_left,
                                      const std::vector<const BoardObservation*>& obs_right) {
  std::array<std::vector<double>, 2> intr = intrinsics;
  std::vector<PoseVec> p = left_from_board;
  PoseVec stereo = right_from_left;
  ceres::Problem problem;
  for (auto& in : intr) setIntrinsicsBlock(&problem, type, &in, false);
  addStereo(&problem, type, &intr, &p, &stereo, obs_left, obs_right);
  return covariance(&problem, type, {intr[0].data(), intr[1].data()}, static_cast<int>(intr[0].size()));
}

std::vector<Eigen::Vector2d> residuals(ModelType type, const std::vector<double>& intr,
                                       const PoseVec& pose, const BoardObservation& obs) {
  std::vector<Eigen::Vector2d> out(obs.pixels.size());
  const int n = static_cast<int>(intr.size());
  for (size_t k = 0; k < obs.pixels.size(); ++k) {
    double p[3], px[2];
    transform(pose.data(), obs.board_points[k].data(), p);
    if (projectWithParams(type, intr.data(), n, p, px)) {
      out[k] = Eigen::Vector2d(px[0], px[1]) - obs.pixels[k];
    } else {
      out[k].setConstant(std::numeric_limits<double>::quiet_NaN());
    }
  }
  return out;
}

PoseVec compose(const PoseVec& b_from_a, const PoseVec& a_from_c) {
  double Rba[9], Rac[9], R[9];
  ceres::AngleAxisToRotationMatrix(b_from_a.data(), Rba);
  ceres::AngleAxisToRotationMatrix(a_from_c.data(), Rac);
  Eigen::Map<Eigen::Matrix3d> A(Rba), B(Rac), C(R);
  C = A * B;
  PoseVec out;
  ceres::RotationMatrixToAngleAxis(R, out.data());
  const Eigen::Vector3d t = A * Eigen::Vector3d(a_from_c[3], a_from_c[4], a_from_c[5]) +
                            Eigen::Vector3d(b_from_a[3], b_from_a[4], b_from_a[5]);
  out[3] = t.x(), out[4] = t.y(), out[5] = t.z();
  return out;
}

PoseVec inverse(const PoseVec& a_from_b) {
  PoseVec out;
  double R[9];
  ceres::AngleAxisToRotationMatrix(a_from_b.data(), R);
  Eigen::Map<Eigen::Matrix3d> A(R);
  const Eigen::Vector3d t = -(A.transpose() * Eigen::Vector3d(a_from_b[3], a_from_b[4], a_from_b[5]));
  out[0] = -a_from_b[0], out[1] = -a_from_b[1], out[2] = -a_from_b[2];
  out[3] = t.x(), out[4] = t.y(), out[5] = t.z();
  return out;
}

}  // namespace fslab

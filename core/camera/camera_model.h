// Fisheye camera models (spec, "Camera models").
//
// Pixels: u right, v down, (0, 0) the centre of the top-left pixel. A ray's incidence
// angle theta is measured from the optical axis +z, its azimuth phi = atan2(y, x).
// Radial models map a ray to u = cx + fx g(theta) cos(phi), v = cy + fy g(theta) sin(phi).
// Every model has fx, fy, cx, cy and max_fov_deg, the full field of view: a ray with
// theta > max_fov_deg / 2 does not project, and a pixel whose ray would have such a
// theta is outside the image. Fields of view above 180 degrees are normal input.
//
// Each model's formula is written once, templated on the scalar of the point and of
// its parameters (camera_detail::Model<type> in radial_models.h, sphere_models.h,
// ocam_model.h), and used by projection here, by the pose and calibration solvers
// (ceres::Jet) and, through its parameter list, by the rig reader and writer and the
// solver's parameter vector (modelParams). The list of models is written once
// (FSLAB_CAMERA_MODELS); every switch over model types is generated from it or lists
// every model without a `default:`, so that -Wswitch names each place a new model must
// be handled.
//
// Adding a camera model (docs/architecture.md, "Adding a camera model"):
//  1. Here: an X(kNew, "file_name") line in FSLAB_CAMERA_MODELS, and its fields in the
//     CameraModel comment below (reuse coeffs / xi / alpha / beta where they fit; a new
//     field needs a line in validate()'s finite checks too).
//  2. Its formula: template <> struct camera_detail::Model<ModelType::kNew> in the header
//     of its family (or a new one included by camera_model_impl.h) with kParams (the
//     parameters after fx, fy, cx, cy: rig keys, CameraModel fields, counts, the numbers'
//     valid intervals, which validate() checks and the calibration solver keeps to),
//     check() where a parameter has other conditions, project<A, P, T> on any scalar and
//     unproject in double, the formula and its valid set in the comment, and a cited
//     source. Everything written in T(k[i]) terms (model_common.h).
//  3. camera_model.cpp: its domain (the largest theta where the mapping is one to one)
//     in computeLimits().
//  4. core/calib/calibrate.cpp: its start from the equidistant fit (startFromEquidistant);
//     a model that is not calibrated is refused in CalibOptions::check (as ocam).
//     core/calib/bundle.cpp: parameters the solver keeps constant (constantParams).
//  5. core/calib/interop.cpp: its Kalibr / OpenCV form in writeKalibr (or the message of
//     models without one) and in the readers where those tools have the model.
//  6. Tests: its parameter sets in tests/core/camera/test_models.h (the typed tests then
//     cover it: round trips, Jacobians, the domain, invalid parameters), reference
//     projections from a peer or the paper in tests/core/camera/model_projections_test.cpp,
//     a recovery case in tests/core/calib/calibrate_synthetic_test.cpp.
//  7. docs/formats.md, "Camera models": the file form and the formula.
// Nothing else: the rig reader and writer (core/io/rig.cpp), the solver's parameter
// vector, the CLI's and the app's model lists follow from the above.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace fslab {

// X(enumerator, file name)
#define FSLAB_CAMERA_MODELS(X)            \
  X(kEquidistant, "equidistant")          \
  X(kEquisolid, "equisolid")              \
  X(kStereographic, "stereographic")      \
  X(kOrthographic, "orthographic")        \
  X(kPolynomial, "polynomial")            \
  X(kKannalaBrandt, "kannala_brandt")     \
  X(kDoubleSphere, "double_sphere")       \
  X(kEucm, "eucm")                        \
  X(kMei, "mei")                          \
  X(kOcam, "ocam")

enum class ModelType {
#define FSLAB_ENUM(e, name) e,
  FSLAB_CAMERA_MODELS(FSLAB_ENUM)
#undef FSLAB_ENUM
};

std::string_view modelTypeName(ModelType type);
std::optional<ModelType> modelTypeFromName(std::string_view name);
std::vector<ModelType> allModelTypes();

// The intrinsics of one camera. Plain data; which fields matter depends on `type`:
//   polynomial:      coeffs = [c1..cn], n <= 9, g(theta) = sum c_i theta^i
//   kannala_brandt:  coeffs = [k1, k2, k3, k4] (OpenCV cv::fisheye)
//   double_sphere:   xi, alpha (Usenko et al. 2018)
//   eucm:            alpha, beta (Khomutenko et al. 2016)
//   mei:             xi, coeffs = [k1, k2, p1, p2] (cv::omnidir / Kalibr omni-radtan)
//   ocam:            pol (cam2world a0..aN), invpol (world2cam), c, d, e; cx, cy = OCam's
//                    centre in our pixel convention; fx = fy = 1
struct CameraModel {
  ModelType type = ModelType::kEquidistant;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  double max_fov_deg = 180.0;
  std::vector<double> coeffs;
  double xi = 0.0, alpha = 0.0, beta = 0.0;
  std::vector<double> pol, invpol;
  double c = 1.0, d = 0.0, e = 0.0;

  // Throws InputError naming the field relative to the model object, e.g.
  // "fx: must be > 0", "coeffs: kannala_brandt needs 4 values, got 3". The functions
  // below assume a model that passes it (readers call it on load).
  void validate() const;

  // Largest incidence angle (rad) that projects: min(max_fov_deg / 2, the model's own
  // domain limit).
  double maxTheta() const;

  // Projects a point (or direction) in the camera frame to a pixel. Returns false if
  // the ray is outside the field of view or outside the model's domain; *pixel is then
  // unspecified.
  bool project(const Eigen::Vector3d& point_in_cam, Eigen::Vector2d* pixel) const;

  // Same, with the 2x3 Jacobian d(pixel)/d(point_in_cam).
  bool project(const Eigen::Vector3d& point_in_cam, Eigen::Vector2d* pixel,
               Eigen::Matrix<double, 2, 3>* d_pixel_d_point) const;

  // Unprojects a pixel to a unit ray in the camera frame. Returns false if the pixel
  // is outside the model's domain or its ray is outside the field of view.
  bool unproject(const Eigen::Vector2d& pixel, Eigen::Vector3d* ray_in_cam) const;

  // Batch versions: dispatch on the model type happens once per call, not per point.
  // ok[i] = 1 where point i projected.
  void projectMany(const Eigen::Matrix3Xd& points_in_cam, Eigen::Matrix2Xd* pixels,
                   std::vector<unsigned char>* ok) const;
  void unprojectMany(const Eigen::Matrix2Xd& pixels, Eigen::Matrix3Xd* rays_in_cam,
                     std::vector<unsigned char>* ok) const;
};

// k1..k4 of OpenCV's cv::fisheye model (the Kannala-Brandt of Kalibr's pinhole-equi, ROS,
// ORB-SLAM3, basalt, COLMAP, the EuRoC sensor.yaml) for kannala_brandt, and for
// equidistant (all 0: the same mapping); nullopt for the other models.
std::optional<std::vector<double>> fisheyeCoeffs(const CameraModel& m);

// The model's parameter vector: [fx, fy, cx, cy, then the model's parameters in the
// order of its kParams] (numbers, or a list's values in order):
//   polynomial: c1..cn; kannala_brandt: k1..k4; double_sphere: xi, alpha; eucm: alpha,
//   beta; mei: xi, k1, k2, p1, p2; ocam: pol, invpol, c, d, e; others: none.
// The calibration solver's layout, and what the formulas read.
std::vector<double> modelParams(const CameraModel& model);
// Back from such a vector. A model with two lists of free length (ocam) cannot be told
// apart: std::invalid_argument.
CameraModel modelFromParams(ModelType type, const std::vector<double>& params);

// The largest incidence angle (rad) that a pixel of a width x height image sees, capped
// by model.maxTheta() (and equal to it when part of the image lies past the model's
// domain or field of view). Gives a field of view to models imported without one
// (spec: "the largest one over which its mapping is monotonic and inside the image").
double maxThetaInImage(const CameraModel& model, int width, int height);

}  // namespace fslab

// Templated projection on any scalar (double, float, ceres::Jet) for least squares:
//   template <typename T> bool fslab::projectT(const CameraModel&, const T point[3], T pixel[2]);
// and the formula on a parameter vector for the calibration solver, in camera_model_impl.h.

// The solver's projection on a parameter vector (bundle.h) must be the camera library's
// projection: same pixel for every calibratable model, over the whole field of view.
#include <random>

#include <gtest/gtest.h>

#include "core/calib/bundle.h"
#include "core/util/error.h"

namespace fslab {
namespace {

std::vector<CameraModel> models() {
  std::vector<CameraModel> out;
  auto base = [](ModelType t) {
    CameraModel m;
    m.type = t;
    m.fx = 410.0, m.fy = 405.0, m.cx = 640.5, m.cy = 470.25;
    m.max_fov_deg = 200.0;
    return m;
  };
  for (ModelType t : {ModelType::kEquidistant, ModelType::kEquisolid, ModelType::kStereographic}) out.push_back(base(t));
  CameraModel o = base(ModelType::kOrthographic);
  o.max_fov_deg = 170.0;
  out.push_back(o);
  CameraModel p = base(ModelType::kPolynomial);
  p.coeffs = {1.0, -0.01, -0.04, 0.004, 0.001};
  out.push_back(p);
  CameraModel kb = base(ModelType::kKannalaBrandt);
  kb.coeffs = {-0.02, 0.003, -0.001, 0.0002};
  out.push_back(kb);
  CameraModel ds = base(ModelType::kDoubleSphere);
  ds.xi = -0.2, ds.alpha = 0.6;
  ds.max_fov_deg = 190.0;
  out.push_back(ds);
  CameraModel eu = base(ModelType::kEucm);
  eu.alpha = 0.6, eu.beta = 1.1;
  eu.max_fov_deg = 190.0;
  out.push_back(eu);
  CameraModel mei = base(ModelType::kMei);
  mei.xi = 1.5, mei.coeffs = {-0.1, 0.02, 0.001, -0.002};
  mei.max_fov_deg = 180.0;
  mei.fx = 800.0, mei.fy = 790.0;
  out.push_back(mei);
  return out;
}

TEST(Bundle, ProjectionEqualsCameraModel) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const CameraModel& m : models()) {
    SCOPED_TRACE(std::string(modelTypeName(m.type)));
    m.validate();
    const std::vector<double> p = paramsFromModel(m);
    // The layout: 4 + polynomial's n, kannala_brandt 4, double_sphere and eucm 2, mei 5.
    const size_t extra = m.type == ModelType::kPolynomial      ? m.coeffs.size()
                         : m.type == ModelType::kKannalaBrandt ? 4
                         : m.type == ModelType::kDoubleSphere || m.type == ModelType::kEucm ? 2
                         : m.type == ModelType::kMei                                        ? 5
                                                                                            : 0;
    ASSERT_EQ(p.size(), 4 + extra);
    int compared = 0;
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d X(u(rng), u(rng), u(rng));
      Eigen::Vector2d ref, ours;
      if (!m.project(X, &ref)) continue;
      ASSERT_TRUE(projectWithParams(m.type, p.data(), static_cast<int>(p.size()), X.data(), ours.data()));
      EXPECT_NEAR((ref - ours).norm(), 0.0, 1e-9);
      ++compared;
    }
    EXPECT_GT(compared, 500);
    // And the round trip of the parameter vector.
    const CameraModel back = modelFromParams(m.type, p);
    EXPECT_EQ(paramsFromModel(back), p);
  }
}

TEST(Bundle, OcamIsNotCalibrated) {
  CameraModel m;
  m.type = ModelType::kOcam;
  EXPECT_THROW(paramsFromModel(m), InputError);
}

}  // namespace
}  // namespace fslab

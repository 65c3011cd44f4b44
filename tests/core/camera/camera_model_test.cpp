// The typed test every camera model passes: round trips over the whole field of view
// (past 180 deg where the model allows it), Jacobians against finite differences,
// projectT on Jets and floats, the FOV edge, and invalid parameters.
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <ceres/jet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/camera/camera_model.h"
#include "core/camera/camera_model_impl.h"
#include "core/util/error.h"
#include "tests/core/camera/test_models.h"

namespace fslab {
namespace {

using testing::angleBetween;
using testing::kDeg;
using testing::rayAt;

template <ModelType kType>
struct Tag {
  static constexpr ModelType type = kType;
};

using AllModels =
    ::testing::Types<Tag<ModelType::kEquidistant>, Tag<ModelType::kEquisolid>,
                     Tag<ModelType::kStereographic>, Tag<ModelType::kOrthographic>,
                     Tag<ModelType::kPolynomial>, Tag<ModelType::kKannalaBrandt>,
                     Tag<ModelType::kDoubleSphere>, Tag<ModelType::kEucm>,
                     Tag<ModelType::kMei>, Tag<ModelType::kOcam>>;

struct TagName {
  template <class T>
  static std::string GetName(int) {
    return std::string(modelTypeName(T::type));
  }
};

TEST(CameraModelList, TypedTestCoversEveryModel) {
  EXPECT_EQ(allModelTypes().size(), 10u);
  for (ModelType t : allModelTypes()) {
    EXPECT_EQ(modelTypeFromName(modelTypeName(t)), t);
  }
  EXPECT_FALSE(modelTypeFromName("fisheye").has_value());
}

template <class TagT>
class CameraModelTest : public ::testing::Test {
 protected:
  std::vector<CameraModel> models() const { return testing::realisticModels(TagT::type); }
};
TYPED_TEST_SUITE(CameraModelTest, AllModels, TagName);

TYPED_TEST(CameraModelTest, RealisticParametersAreValid) {
  for (const CameraModel& m : this->models()) {
    EXPECT_NO_THROW(m.validate());
    EXPECT_GT(m.maxTheta(), 30 * kDeg);
    EXPECT_LE(m.maxTheta(), 0.5 * m.max_fov_deg * kDeg + 1e-15);
  }
}

// ray -> pixel -> ray over theta in [0, maxTheta - eps] and all azimuths.
TYPED_TEST(CameraModelTest, RayPixelRayRoundTrip) {
  for (const CameraModel& m : this->models()) {
    const double max_theta = m.maxTheta();
    double worst = 0.0;
    int count = 0;
    for (int i = 0; i <= 400; ++i) {
      const double theta = i == 400 ? max_theta * (1 - 1e-9) : max_theta * i / 400.0;
      for (int j = 0; j < 90; ++j) {
        const double scale = 0.5 + (i * 7 + j) % 10;  // projection ignores the distance
        const Eigen::Vector3d ray = rayAt(theta, 2 * M_PI * j / 90.0);
        Eigen::Vector2d px;
        ASSERT_TRUE(m.project(scale * ray, &px)) << "theta " << theta / kDeg;
        Eigen::Vector3d back;
        ASSERT_TRUE(m.unproject(px, &back)) << "theta " << theta / kDeg << " px " << px.transpose();
        EXPECT_NEAR(back.norm(), 1.0, 1e-12);
        worst = std::max(worst, angleBetween(ray, back));
        ++count;
      }
    }
    EXPECT_LE(worst, 1e-9) << "fov " << m.max_fov_deg;
    EXPECT_EQ(count, 401 * 90);
  }
}

// pixel -> ray -> pixel over a grid covering the image circle.
TYPED_TEST(CameraModelTest, PixelRayPixelRoundTrip) {
  for (const CameraModel& m : this->models()) {
    // The bounding box of the FOV's edge.
    Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
    for (int j = 0; j < 360; ++j) {
      Eigen::Vector2d px;
      ASSERT_TRUE(m.project(rayAt(m.maxTheta() * (1 - 1e-9), j * kDeg), &px));
      lo = lo.cwiseMin(px), hi = hi.cwiseMax(px);
    }
    int inside = 0, total = 0;
    double worst = 0.0;
    for (int a = 0; a <= 80; ++a) {
      for (int b = 0; b <= 80; ++b, ++total) {
        const Eigen::Vector2d px(lo.x() + (hi.x() - lo.x()) * a / 80.0,
                                 lo.y() + (hi.y() - lo.y()) * b / 80.0);
        Eigen::Vector3d ray;
        if (!m.unproject(px, &ray)) continue;
        ++inside;
        Eigen::Vector2d back;
        ASSERT_TRUE(m.project(ray, &back)) << px.transpose();
        worst = std::max(worst, (back - px).norm());
      }
    }
    EXPECT_LE(worst, 1e-6);
    EXPECT_GT(inside, total / 2);  // the image circle fills pi/4 of its box
  }
}

// The batch functions agree with the per-point ones.
TYPED_TEST(CameraModelTest, ManyEqualsOne) {
  for (const CameraModel& m : this->models()) {
    Eigen::Matrix3Xd points(3, 200);
    for (int i = 0; i < 200; ++i) points.col(i) = rayAt(i * 0.6 * kDeg, i * 0.37) * (1 + i % 3);
    Eigen::Matrix2Xd pixels;
    std::vector<unsigned char> ok;
    m.projectMany(points, &pixels, &ok);
    Eigen::Matrix3Xd rays;
    std::vector<unsigned char> ok_back;
    m.unprojectMany(pixels, &rays, &ok_back);
    for (int i = 0; i < 200; ++i) {
      Eigen::Vector2d px;
      const bool one = m.project(points.col(i), &px);
      ASSERT_EQ(bool(ok[i]), one) << i;
      if (!one) {
        EXPECT_FALSE(ok_back[i]);
        continue;
      }
      EXPECT_EQ(pixels.col(i), px);
      Eigen::Vector3d ray;
      ASSERT_TRUE(m.unproject(px, &ray));
      ASSERT_TRUE(ok_back[i]);
      EXPECT_EQ(rays.col(i), ray);
    }
  }
}

TYPED_TEST(CameraModelTest, OpticalAxis) {
  for (const CameraModel& m : this->models()) {
    Eigen::Vector2d px;
    Eigen::Matrix<double, 2, 3> J;
    ASSERT_TRUE(m.project(Eigen::Vector3d(0, 0, 2), &px, &J));
    EXPECT_NEAR(px.x(), m.cx, 1e-12);
    EXPECT_NEAR(px.y(), m.cy, 1e-12);
    EXPECT_TRUE(J.allFinite()) << J;
    Eigen::Vector3d ray;
    ASSERT_TRUE(m.unproject(Eigen::Vector2d(m.cx, m.cy), &ray));
    EXPECT_NEAR(angleBetween(ray, Eigen::Vector3d::UnitZ()), 0.0, 1e-15);
    EXPECT_FALSE(m.project(Eigen::Vector3d::Zero(), &px));
    EXPECT_FALSE(m.project(Eigen::Vector3d(0, 0, -1), &px));
  }
}

TYPED_TEST(CameraModelTest, JacobianMatchesCentralDifferences) {
  for (const CameraModel& m : this->models()) {
    std::vector<Eigen::Vector3d> points = {{0, 0, 1}, {1e-12, -2e-12, 3}, {1e-5, 2e-5, 1}};
    for (int i = 0; i < 60; ++i) {
      points.push_back(rayAt(m.maxTheta() * 0.99 * i / 59.0, 0.7 + i * 0.41) * (0.5 + i % 4));
    }
    for (const Eigen::Vector3d& p : points) {
      Eigen::Vector2d px;
      Eigen::Matrix<double, 2, 3> J;
      ASSERT_TRUE(m.project(p, &px, &J));
      Eigen::Vector2d px_plain;
      ASSERT_TRUE(m.project(p, &px_plain));
      EXPECT_LE((px - px_plain).norm(), 1e-9);
      Eigen::Matrix<double, 2, 3> J_fd;
      const double h = 1e-6 * p.norm();
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector2d a, b;
        ASSERT_TRUE(m.project(p + h * Eigen::Vector3d::Unit(k), &a));
        ASSERT_TRUE(m.project(p - h * Eigen::Vector3d::Unit(k), &b));
        J_fd.col(k) = (a - b) / (2 * h);
      }
      EXPECT_LE((J - J_fd).norm(), 1e-5 * J.norm()) << "p " << p.transpose() << "\nJ\n"
                                                      << J << "\nfd\n" << J_fd;
    }
  }
}

TYPED_TEST(CameraModelTest, ProjectTOnJetsAndFloats) {
  using Jet = ceres::Jet<double, 3>;
  for (const CameraModel& m : this->models()) {
    const auto limits = camera_detail::computeLimits(m);
    for (int i = 0; i < 50; ++i) {
      const Eigen::Vector3d p = rayAt(m.maxTheta() * 0.999 * i / 49.0, 0.3 + 1.1 * i);
      Eigen::Vector2d px;
      ASSERT_TRUE(m.project(p, &px));
      const Jet pj[3] = {Jet(p.x(), 0), Jet(p.y(), 1), Jet(p.z(), 2)};
      Jet pxj[2];
      ASSERT_TRUE(projectT(m, pj, pxj));
      EXPECT_NEAR(pxj[0].a, px.x(), 1e-9);
      EXPECT_NEAR(pxj[1].a, px.y(), 1e-9);
      EXPECT_TRUE(pxj[0].v.allFinite() && pxj[1].v.allFinite());
      const float pf[3] = {float(p.x()), float(p.y()), float(p.z())};
      float pxf[2];
      ASSERT_TRUE(projectT(m, limits, pf, pxf));
      // The float point itself differs from p by ~6e-8; move the reference with it.
      Eigen::Vector2d px_of_pf;
      ASSERT_TRUE(m.project(Eigen::Vector3d(pf[0], pf[1], pf[2]), &px_of_pf));
      EXPECT_NEAR(pxf[0], px_of_pf.x(), 1e-3);
      EXPECT_NEAR(pxf[1], px_of_pf.y(), 1e-3);
    }
  }
}

TYPED_TEST(CameraModelTest, OutsideFieldOfViewFails) {
  for (const CameraModel& m : this->models()) {
    const double max_theta = m.maxTheta();
    for (int j = 0; j < 12; ++j) {
      Eigen::Vector2d px;
      EXPECT_TRUE(m.project(rayAt(max_theta - 1e-6, j * 0.5), &px));
      EXPECT_FALSE(m.project(rayAt(max_theta + 1e-6, j * 0.5), &px)) << j;
      EXPECT_FALSE(m.project(rayAt(M_PI - 1e-3, j * 0.5), &px));
    }
    // A pixel whose ray lies just past the FOV, found with a wider copy of the model.
    CameraModel wide = m;
    wide.max_fov_deg = std::min(359.0, m.max_fov_deg + 20);
    if (wide.maxTheta() > max_theta + 1e-3) {
      for (int j = 0; j < 12; ++j) {
        Eigen::Vector2d px;
        ASSERT_TRUE(wide.project(rayAt(max_theta + 1e-4, j * 0.5), &px));
        Eigen::Vector3d ray;
        EXPECT_FALSE(m.unproject(px, &ray)) << px.transpose();
        EXPECT_TRUE(wide.unproject(px, &ray));
      }
    }
    if (m.max_fov_deg == 214) {  // the paper's lens: 100 deg off the axis is in view
      Eigen::Vector2d px;
      Eigen::Vector3d ray;
      ASSERT_TRUE(m.project(rayAt(100 * kDeg, 0.4), &px));
      ASSERT_TRUE(m.unproject(px, &ray));
      EXPECT_NEAR(std::acos(ray.z()), 100 * kDeg, 1e-9);
    }
  }
}

void expectRejected(const CameraModel& m, const std::string& message) {
  try {
    m.validate();
    ADD_FAILURE() << "accepted; expected: " << message;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(message));
  }
}

using Mutation = std::function<void(CameraModel*)>;

TYPED_TEST(CameraModelTest, InvalidParametersRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const CameraModel good = this->models().front();
  std::vector<std::pair<Mutation, std::string>> cases = {
      {[](CameraModel* m) { m->fx = 0; }, "fx: must be > 0"},
      {[](CameraModel* m) { m->fy = -1; }, "fy: must be > 0"},
      {[&](CameraModel* m) { m->cx = nan; }, "cx: must be finite"},
      {[&](CameraModel* m) { m->cy = inf; }, "cy: must be finite"},
      {[&](CameraModel* m) { m->fx = nan; }, "fx: must be finite"},
      {[](CameraModel* m) { m->max_fov_deg = 0; }, "max_fov_deg: must be in (0, 360)"},
      {[](CameraModel* m) { m->max_fov_deg = 360; }, "max_fov_deg: must be in (0, 360)"},
      {[&](CameraModel* m) { m->xi = nan; }, "xi: must be finite"},
  };
  auto add = [&](Mutation f, std::string msg) { cases.emplace_back(std::move(f), msg); };
  switch (TypeParam::type) {
    case ModelType::kPolynomial:
      add([](CameraModel* m) { m->coeffs.clear(); }, "coeffs: polynomial needs 1 to 9 values");
      add([](CameraModel* m) { m->coeffs.resize(10, 0.0); }, "coeffs: polynomial needs 1 to 9");
      add([](CameraModel* m) { m->coeffs[0] = 0; }, "coeffs[0]: c1 must be > 0");
      add([&](CameraModel* m) { m->coeffs[2] = nan; }, "coeffs[2]: must be finite");
      break;
    case ModelType::kKannalaBrandt:
      add([](CameraModel* m) { m->coeffs.pop_back(); },
          "coeffs: kannala_brandt needs 4 values, got 3");
      add([&](CameraModel* m) { m->coeffs[3] = inf; }, "coeffs[3]: must be finite");
      break;
    case ModelType::kDoubleSphere:
      add([](CameraModel* m) { m->alpha = 1.2; }, "alpha: must be in [0, 1]");
      add([](CameraModel* m) { m->alpha = -0.1; }, "alpha: must be in [0, 1]");
      add([](CameraModel* m) { m->xi = -1; }, "xi: must be in (-1, 1]");
      add([](CameraModel* m) { m->xi = 1.5; }, "xi: must be in (-1, 1]");
      break;
    case ModelType::kEucm:
      add([](CameraModel* m) { m->beta = 0; }, "beta: must be > 0");
      add([](CameraModel* m) { m->alpha = 1.01; }, "alpha: must be in [0, 1]");
      break;
    case ModelType::kMei:
      add([](CameraModel* m) { m->xi = -0.1; }, "xi: must be >= 0");
      add([](CameraModel* m) { m->coeffs = {0, 0}; }, "coeffs: mei needs 4 values, got 2");
      break;
    case ModelType::kOcam:
      add([](CameraModel* m) { m->pol.clear(); }, "pol: must not be empty");
      add([](CameraModel* m) { m->invpol.clear(); }, "invpol: must not be empty");
      add([](CameraModel* m) { m->pol[0] = 10; }, "pol[0]: must be < 0");
      add([&](CameraModel* m) { m->invpol[1] = nan; }, "invpol[1]: must be finite");
      add([](CameraModel* m) { m->fx = 2; }, "fx: must be 1 for ocam");
      add([](CameraModel* m) { m->c = 0, m->d = 1, m->e = 1; }, "c: c - d * e must be > 0");
      break;
    case ModelType::kEquidistant:
    case ModelType::kEquisolid:
    case ModelType::kStereographic:
    case ModelType::kOrthographic:  // no parameters of their own
      break;
  }
  for (const auto& [mutate, message] : cases) {
    CameraModel bad = good;
    mutate(&bad);
    expectRejected(bad, message);
  }
}

// Domain limits that do not come from max_fov_deg.
TEST(CameraModelDomain, OrthographicStopsAt90Degrees) {
  const CameraModel m = testing::makeModel(ModelType::kOrthographic, 500, 500, 500, 500, 220);
  EXPECT_DOUBLE_EQ(m.maxTheta(), M_PI / 2);
  Eigen::Vector2d px;
  EXPECT_TRUE(m.project(rayAt(89.9 * kDeg, 1.0), &px));
  EXPECT_FALSE(m.project(rayAt(90.1 * kDeg, 1.0), &px));
}

TEST(CameraModelDomain, KannalaBrandtStopsWhereCurveTurns) {
  CameraModel m = testing::realisticModels(ModelType::kKannalaBrandt)[1];  // OpenCV's JY
  m.max_fov_deg = 359;
  const double t = m.maxTheta();
  const double* k = m.coeffs.data();
  auto dg = [&](double x) {
    return 1 + 3 * k[0] * x * x + 5 * k[1] * std::pow(x, 4) + 7 * k[2] * std::pow(x, 6) +
           9 * k[3] * std::pow(x, 8);
  };
  EXPECT_GT(t, 80 * kDeg);
  EXPECT_LT(t, 120 * kDeg);
  EXPECT_NEAR(dg(t), 0.0, 1e-9);
  for (double x = 0; x < t; x += 0.01) EXPECT_GT(dg(x), 0.0);
  Eigen::Vector2d px;
  EXPECT_TRUE(m.project(rayAt(t - 0.01, 0.2), &px));
  EXPECT_FALSE(m.project(rayAt(t + 0.01, 0.2), &px));
}

TEST(CameraModelDomain, MeiFoldsAtMinusOneOverXi) {
  CameraModel m = testing::realisticModels(ModelType::kMei)[0];
  m.coeffs = {0, 0, 0, 0};
  m.max_fov_deg = 359;
  EXPECT_NEAR(m.maxTheta(), std::acos(-1 / m.xi), 1e-12);
  m.xi = 0.8;  // xi <= 1: the denominator z + xi |p| vanishes at cos(theta) = -xi
  EXPECT_NEAR(m.maxTheta(), std::acos(-0.8), 1e-12);
  m.xi = 1.1;
  m.coeffs = {-0.3, 0.0, 0, 0};  // r (1 - 0.3 r^2) turns at r^2 = 1 / 0.9
  const double r = std::sqrt(1 / 0.9);
  const double t = m.maxTheta();
  EXPECT_NEAR(std::sin(t) / (std::cos(t) + m.xi), r, 1e-9);
}

}  // namespace
}  // namespace fslab

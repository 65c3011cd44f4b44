// Per-model test projections (basalt's habit): fixed rays and the pixels a peer or the
// model's paper gives for them, computed independently of fslab by
// model_projections_reference.py beside this file (OpenCV's cv2.fisheye and cv2.omnidir,
// mrcal, or the published formula in 50-digit arithmetic; the source is named on each
// row). Every model has rows; each row is checked in both directions, and the model's
// formula through the calibration solver's entry point gives the same pixel.
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/camera/camera_model.h"
#include "core/camera/camera_model_impl.h"
#include "tests/core/camera/test_models.h"

namespace fslab {
namespace {

using testing::angleBetween;
using testing::kDeg;
using testing::rayAt;

struct Projection {
  const char* model;
  double theta_deg, phi_deg;  // the ray
  double u, v;                // its pixel
};

// The first parameter set of each model in test_models.h (kannala_brandt: the second,
// OpenCV's fisheyeTest.Calibration result).
const Projection kProjections[] = {
    {"equidistant", 10, 30, 829.1238333998575, 803.0785368019044},  // cv2.fisheye, D = 0
    {"equidistant", 45, 200, 466.604003580015, 657.9828136932557},  // cv2.fisheye, D = 0
    {"equidistant", 80, 300, 1052.1282944152354, 274.50933280113964},  // cv2.fisheye, D = 0
    {"equidistant", 100, 135, 264.34350725356506, 1270.6564927464349},  // g = theta
    {"equisolid", 10, 30, 832.4120150824491, 804.9769693814931},  // g = 2 sin(theta / 2)
    {"equisolid", 45, 200, 458.23987415817163, 654.9385195481545},  // g = 2 sin(theta / 2)
    {"equisolid", 80, 300, 1043.898672165212, 288.76345666527936},  // g = 2 sin(theta / 2)
    {"equisolid", 100, 135, 301.6593104390564, 1233.3406895609437},  // g = 2 sin(theta / 2)
    {"stereographic", 10, 30, 812.9604430939595, 793.7465990577772},  // mrcal LENSMODEL_STEREOGRAPHIC
    {"stereographic", 45, 200, 533.9599432051355, 682.498370817831},  // mrcal LENSMODEL_STEREOGRAPHIC
    {"stereographic", 80, 300, 1019.229889353184, 331.49104185659354},  // mrcal LENSMODEL_STEREOGRAPHIC
    {"stereographic", 100, 135, 261.8817719039224, 1273.1182280960775},  // mrcal LENSMODEL_STEREOGRAPHIC
    {"orthographic", 10, 30, 872.7686132263048, 828.2768621834256},  // g = sin(theta)
    {"orthographic", 45, 200, 302.3758829279277, 598.2086661464173},  // g = sin(theta)
    {"orthographic", 80, 300, 1112.1827135542728, 170.49202763328975},  // g = sin(theta)
    {"polynomial", 10, 30, 828.0642940992312, 802.4668115014708},  // g = sum c_i theta^i
    {"polynomial", 45, 200, 477.02801886374476, 661.7768449780693},  // g = sum c_i theta^i
    {"polynomial", 80, 300, 1029.4155851239957, 313.8488992711082},  // g = sum c_i theta^i
    {"polynomial", 100, 135, 322.21635699334445, 1212.7836430066557},  // g = sum c_i theta^i
    {"kannala_brandt", 10, 30, 704.8684468949775, 430.85054883154265},  // cv2.fisheye.projectPoints
    {"kannala_brandt", 45, 200, 208.80949688320652, 231.56718288385701},  // cv2.fisheye.projectPoints
    {"kannala_brandt", 80, 300, 1000.7748352231481, -279.1805998526025},  // cv2.fisheye.projectPoints
    {"double_sphere", 10, 30, 833.6229408060682, 804.0888380221669},  // Usenko et al. 2018, eq. 40-41
    {"double_sphere", 45, 200, 445.0797427048969, 648.916855138029},  // Usenko et al. 2018, eq. 40-41
    {"double_sphere", 80, 300, 1069.6198812576176, 243.9091002207069},  // Usenko et al. 2018, eq. 40-41
    {"double_sphere", 100, 135, 246.99993501184102, 1285.3103505539004},  // Usenko et al. 2018, eq. 40-41
    {"eucm", 10, 30, 829.4821984830409, 803.1981574206627},  // Khomutenko et al. 2016, eq. 3
    {"eucm", 45, 200, 464.09165867235896, 657.3377403068814},  // Khomutenko et al. 2016, eq. 3
    {"eucm", 80, 300, 1053.3137683820114, 273.66345597265837},  // Khomutenko et al. 2016, eq. 3
    {"eucm", 100, 135, 273.41437443406176, 1260.380538674314},  // Khomutenko et al. 2016, eq. 3
    {"mei", 10, 30, 829.5240181940952, 803.3552438817972},  // cv2.omnidir.projectPoints
    {"mei", 45, 200, 452.14713232676706, 652.6677869014695},  // cv2.omnidir.projectPoints
    {"mei", 80, 300, 1096.148350751019, 197.5923595709486},  // cv2.omnidir.projectPoints
    {"mei", 100, 135, 130.42924914911623, 1405.5061493043527},  // cv2.omnidir.projectPoints
};

// ocam: the OCamCalib sample's cam2world (Scaramuzza's formula) at fixed pixels.
struct OcamRay {
  double u, v;     // pixel (column, row)
  double x, y, z;  // its unit ray, our axes
};
const OcamRay kOcamRays[] = {
    {600.0, 300.0, 0.17063332931676256, -0.14763096622679128, 0.9742121764468052},  // cam2world
    {900.5, 700.25, 0.6473931786459177, 0.5219405645296036, 0.5553918610686095},  // cam2world
    {100.0, 50.0, -0.6593811660071982, -0.5395279496141171, 0.5235705009835586},  // cam2world
};

CameraModel referenceModel(ModelType type) {
  const std::vector<CameraModel> sets = testing::realisticModels(type);
  return type == ModelType::kKannalaBrandt ? sets.at(1) : sets.front();
}

TEST(ModelProjections, EveryModelHasReferenceRows) {
  for (ModelType t : allModelTypes()) {
    int rows = 0;
    for (const Projection& p : kProjections) rows += modelTypeFromName(p.model) == t;
    if (t == ModelType::kOcam) rows = static_cast<int>(std::size(kOcamRays));
    EXPECT_GE(rows, 3) << modelTypeName(t);
  }
}

TEST(ModelProjections, MatchPeersAndPapers) {
  for (const Projection& p : kProjections) {
    const CameraModel m = referenceModel(*modelTypeFromName(p.model));
    SCOPED_TRACE(std::string(p.model) + " theta " + std::to_string(p.theta_deg) + " phi " +
                 std::to_string(p.phi_deg));
    const Eigen::Vector3d ray = rayAt(p.theta_deg * kDeg, p.phi_deg * kDeg);
    Eigen::Vector2d px;
    ASSERT_TRUE(m.project(ray, &px));
    EXPECT_NEAR(px.x(), p.u, 1e-8);
    EXPECT_NEAR(px.y(), p.v, 1e-8);
    Eigen::Vector3d back;
    ASSERT_TRUE(m.unproject(Eigen::Vector2d(p.u, p.v), &back));
    EXPECT_LT(angleBetween(back, ray), 1e-10);
    // The calibration solver's entry point: the same formula on the parameter vector.
    using camera_detail::Assoc;
    const std::vector<double> k = modelParams(m);
    Eigen::Vector2d solver_px;
    ASSERT_TRUE(camera_detail::projectWithParams<Assoc::kSolver>(
        m.type, k.data(), static_cast<int>(k.size()), camera_detail::Limits::unbounded(), ray.data(),
        solver_px.data()));
    EXPECT_NEAR((solver_px - px).norm(), 0.0, 1e-9);
  }
}

TEST(ModelProjections, OcamMatchesCam2World) {
  const CameraModel m = referenceModel(ModelType::kOcam);
  for (const OcamRay& r : kOcamRays) {
    const Eigen::Vector3d ray(r.x, r.y, r.z);
    Eigen::Vector2d px;
    ASSERT_TRUE(m.project(ray, &px));
    EXPECT_NEAR(px.x(), r.u, 1e-7);
    EXPECT_NEAR(px.y(), r.v, 1e-7);
    Eigen::Vector3d back;
    ASSERT_TRUE(m.unproject(Eigen::Vector2d(r.u, r.v), &back));
    EXPECT_LT(angleBetween(back, ray), 1e-10);
  }
}

}  // namespace
}  // namespace fslab

// mrcal .cameramodel import and export (core/calib/mrcal_format.h). With mrcal itself
// (python3-mrcal, run through tests/core/calib/mrcal_peer.py): files that mrcal writes are
// read, files that fslab writes are read by mrcal.cameramodel, and a spread of directions
// projects through mrcal.project and through fslab's model within 1e-6 px both ways; the
// extrinsics agree. Without mrcal those checks are skipped with a message saying so; the
// round trips and refusals run always.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "core/calib/interop.h"
#include "core/util/atomic_file.h"
#include "tests/core/calib/projection_checks.h"
#include "tests/support/input_error.h"

namespace fslab {
namespace {
namespace fs = std::filesystem;
using testing::errorOf;
using testing::formatTestRig;
using testing::spreadOfDirections;
using testing::worstPixelDistance;

const char* kPython = "/usr/bin/python3";  // Debian's, where python3-mrcal installs
const fs::path kPeer = fs::path(FSLAB_TEST_DATA_DIR).parent_path() / "core" / "calib" / "mrcal_peer.py";

fs::path tmpDir() { return testing::testDir("mrcal_format_test"); }

bool haveMrcal() {
  static const bool have =
      std::system((std::string(kPython) + " -c 'import mrcal' >/dev/null 2>&1").c_str()) == 0;
  return have;
}

#define REQUIRE_MRCAL()                                                                               \
  if (!haveMrcal()) GTEST_SKIP() << "python3-mrcal is not installed (installers/install-deps.sh --test): " \
                                    "the checks against mrcal itself did not run"

void peer(const std::string& args) {
  const std::string cmd = std::string(kPython) + " " + kPeer.string() + " " + args;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

// mrcal.project of `dirs` through the model file, and its rt_cam_ref.
std::vector<Eigen::Vector2d> mrcalProject(const fs::path& model, const std::vector<Eigen::Vector3d>& dirs,
                                          std::vector<double>* rt) {
  const fs::path in = tmpDir() / "dirs.txt", out = tmpDir() / "projected.txt";
  {
    std::ofstream f(in);
    f.precision(17);
    for (const Eigen::Vector3d& d : dirs) f << d.x() << " " << d.y() << " " << d.z() << "\n";
  }
  peer("project " + model.string() + " " + in.string() + " " + out.string());
  std::istringstream lines(readFile(out));
  std::vector<Eigen::Vector2d> q(dirs.size());
  for (Eigen::Vector2d& p : q) lines >> p.x() >> p.y();
  rt->assign(6, 0.0);
  for (double& x : *rt) lines >> x;
  return q;
}

// Worst distance between fslab's projection and mrcal's of the same file.
double worstAgainstMrcal(const CameraModel& m, const fs::path& model, std::vector<double>* rt) {
  const std::vector<Eigen::Vector3d> dirs = spreadOfDirections(m);
  const std::vector<Eigen::Vector2d> q = mrcalProject(model, dirs, rt);
  double worst = 0.0;
  for (size_t i = 0; i < dirs.size(); ++i) {
    Eigen::Vector2d p;
    if (!m.project(dirs[i], &p)) return 1e300;
    worst = std::max(worst, (p - q[i]).norm());
  }
  return worst;
}

// The exact models: a stereographic camera and a pinhole with k1, k2, p1, p2 (mei, xi 0).
Rig exactRig(ModelType type) {
  Rig rig = formatTestRig(type == ModelType::kMei ? ModelType::kMei : ModelType::kEquidistant);
  RigCamera& c = rig.cameras[1];  // the right camera: a pose that is not the identity
  if (type == ModelType::kStereographic) {
    c.model = CameraModel();
    c.model.type = ModelType::kStereographic;
    c.model.fx = 300.2, c.model.fy = 300.9, c.model.cx = 641.3, c.model.cy = 398.2;
  } else {
    c.model.xi = 0.0, c.model.fx = 600.5, c.model.fy = 601.1;
  }
  setFovFromImage(&c.model, c.width, c.height);
  Rig one;
  one.cameras.push_back(c);
  return one;
}

TEST(MrcalFormat, RoundTripsExactModels) {
  for (ModelType t : {ModelType::kStereographic, ModelType::kMei}) {
    SCOPED_TRACE(std::string(modelTypeName(t)));
    const Rig rig = exactRig(t);
    const fs::path p = tmpDir() / ("round_" + std::string(modelTypeName(t)) + ".cameramodel");
    EXPECT_EQ(outputFormatFor(p), CalibFileFormat::kMrcal);
    writeCalibrationFile(p, rig, CalibFileFormat::kMrcal);
    EXPECT_EQ(detectInputFormat(p), CalibFileFormat::kMrcal);
    const Rig back = readCalibrationFile(p, CalibFileFormat::kMrcal);
    const CameraModel &a = rig.cameras[0].model, &b = back.cameras[0].model;
    EXPECT_EQ(b.type, a.type);
    EXPECT_EQ(b.fx, a.fx);
    EXPECT_EQ(b.coeffs, a.coeffs);
    EXPECT_NEAR(b.max_fov_deg, a.max_fov_deg, 1e-9);
    EXPECT_LT(worstPixelDistance(a, b, spreadOfDirections(a)), 1e-9);
    EXPECT_LT((back.cameras[0].pose->position - rig.cameras[0].pose->position).norm(), 1e-15);
    EXPECT_LT(back.cameras[0].pose->orientation.angularDistance(rig.cameras[0].pose->orientation), 1e-15);
  }
}

TEST(MrcalFormat, ExportsProjectAsMrcalProjectsThem) {
  REQUIRE_MRCAL();
  for (ModelType t : {ModelType::kStereographic, ModelType::kMei}) {
    SCOPED_TRACE(std::string(modelTypeName(t)));
    const Rig rig = exactRig(t);
    const fs::path p = tmpDir() / ("export_" + std::string(modelTypeName(t)) + ".cameramodel");
    writeCalibrationFile(p, rig, CalibFileFormat::kMrcal);
    std::vector<double> rt;
    const double worst = worstAgainstMrcal(rig.cameras[0].model, p, &rt);
    EXPECT_LT(worst, 1e-6);
    RecordProperty("worst_export_" + std::string(modelTypeName(t)) + "_px", testing::pixelText(worst));
    // mrcal's rt_cam_ref is the camera's camera_from_world.
    const Eigen::Vector3d r(rt[0], rt[1], rt[2]), tr(rt[3], rt[4], rt[5]);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
    const Pose& pose = *rig.cameras[0].pose;
    EXPECT_LT((R - pose.orientation.toRotationMatrix().transpose()).norm(), 1e-12);
    EXPECT_LT((tr + R * pose.position).norm(), 1e-12);
  }
}

TEST(MrcalFormat, ReadsWhatMrcalWrites) {
  REQUIRE_MRCAL();
  struct Case {
    std::string lensmodel, intrinsics;
    ModelType type;
  };
  const std::vector<Case> cases = {
      {"LENSMODEL_STEREOGRAPHIC", "310.5 311.25 639.5 401.75", ModelType::kStereographic},
      {"LENSMODEL_PINHOLE", "610.5 611.25 639.5 401.75", ModelType::kMei},
      {"LENSMODEL_OPENCV4", "610.5 611.25 639.5 401.75 -0.21 0.043 0.0012 -0.0009", ModelType::kMei},
      {"LENSMODEL_OPENCV5", "610.5 611.25 639.5 401.75 -0.21 0.043 0.0012 -0.0009 0", ModelType::kMei},
      {"LENSMODEL_OPENCV8", "610.5 611.25 639.5 401.75 -0.21 0.043 0.0012 -0.0009 0 0 0 0", ModelType::kMei},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.lensmodel);
    const fs::path p = tmpDir() / (c.lensmodel + ".cameramodel");
    peer("write " + p.string() + " " + c.lensmodel + " 1280 800 " + c.intrinsics + " --rt 0.01 -0.02 0.03 0.1 0.02 -0.01");
    const Rig rig = readCalibrationFile(p, detectInputFormat(p));
    ASSERT_EQ(rig.cameras.size(), 1u);
    const CameraModel& m = rig.cameras[0].model;
    EXPECT_EQ(m.type, c.type);
    std::vector<double> rt;
    const double worst = worstAgainstMrcal(m, p, &rt);
    EXPECT_LT(worst, 1e-6);
    RecordProperty("worst_import_" + c.lensmodel + "_px", testing::pixelText(worst));
    const Eigen::Vector3d r(rt[0], rt[1], rt[2]);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
    EXPECT_LT((R.transpose() - rig.cameras[0].pose->orientation.toRotationMatrix()).norm(), 1e-12);
    EXPECT_LT((rig.cameras[0].pose->position + R.transpose() * Eigen::Vector3d(rt[3], rt[4], rt[5])).norm(), 1e-12);
  }
}

TEST(MrcalFormat, ModelsWithoutAnExactFormAreRefused) {
  const fs::path d = tmpDir();
  struct Case {
    std::string lensmodel, intrinsics, message;
  };
  const std::vector<Case> cases = {
      {"LENSMODEL_OPENCV8", "610 611 640 400 -0.2 0.04 0.001 -0.001 0 0 0.5 0", "LENSMODEL_OPENCV8 with k5 = 0.5"},
      {"LENSMODEL_OPENCV5", "610 611 640 400 -0.2 0.04 0.001 -0.001 0.01", "LENSMODEL_OPENCV5 with k3 = 0.01"},
      {"LENSMODEL_CAHVOR", "610 611 640 400 0 0 0 0 0", "LENSMODEL_CAHVOR has no exact fslab model"},
      {"LENSMODEL_SPLINED_STEREOGRAPHIC_order=3_Nx=30_Ny=18_fov_x_deg=170", "1 1 1 1",
       "the splined model is not read yet"},
      {"LENSMODEL_OPENCV4", "610 611 640 400 -0.2", "intrinsics: LENSMODEL_OPENCV4 needs 8 numbers, got 5"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.lensmodel);
    const fs::path p = d / "refused.cameramodel";
    std::string list;
    for (char ch : c.intrinsics) list += ch == ' ' ? std::string(", ") : std::string(1, ch);
    writeFileAtomic(p, "{\n    'lensmodel':  '" + c.lensmodel + "',\n    'intrinsics': [ " + list +
                           ",],\n    'imagersize': [ 1280, 800,],\n}\n");
    const std::string e = errorOf([&] { readCalibrationFile(p, CalibFileFormat::kMrcal); });
    EXPECT_NE(e.find(p.string()), std::string::npos) << e;
    EXPECT_NE(e.find(c.message), std::string::npos) << e;
  }
  // A calibrated model as mrcal-calibrate-cameras writes it: the region, the camera's index
  // and the optimization inputs as a bytes literal (numpy's npz, escapes and all).
  writeFileAtomic(d / "calibrated.cameramodel",
                  "# generated on 2026-12-18 with mrcal-calibrate-cameras\n{\n"
                  "    'lensmodel':  'LENSMODEL_OPENCV8',\n"
                  "    'intrinsics': [ 610.5, 611.25, 639.5, 401.75, -0.21, 0.043, 0.0012, -0.0009, 0, 0, 0, 0,],\n"
                  "    'valid_intrinsics_region': [\n    [ 10, 20 ],\n    [ 1200, 20 ],\n    [ 10, 20 ],\n],\n\n"
                  "    'extrinsics': [ 0, 0, 0, 0, 0, 0,],\n    'imagersize': [ 1280, 800,],\n"
                  "    'icam_intrinsics': 0,\n"
                  "    'optimization_inputs': b'PK\\x03\\x04\\x14\\x00\\\'descr\\\': \\'<f8\\' ]}\\n',\n\n}\n");
  EXPECT_EQ(readCalibrationFile(d / "calibrated.cameramodel", CalibFileFormat::kMrcal).cameras[0].model.fx, 610.5);
  // Text that is not a Python dict literal: the line named.
  writeFileAtomic(d / "broken.cameramodel", "{\n    'lensmodel':  'LENSMODEL_OPENCV4',\n    'intrinsics': [ 1, 2 3],\n}\n");
  const std::string e = errorOf([&] { readCalibrationFile(d / "broken.cameramodel", CalibFileFormat::kMrcal); });
  EXPECT_NE(e.find("cannot be parsed: line 3: ',' or ']' expected"), std::string::npos) << e;
  // Export: no exact mrcal model for fslab's fisheye models.
  for (ModelType t : {ModelType::kKannalaBrandt, ModelType::kEquidistant, ModelType::kDoubleSphere}) {
    const Rig rig = selectCameras(formatTestRig(t), "left", CalibFileFormat::kMrcal);
    const std::string w = errorOf([&] { writeCalibrationFile(d / "no.cameramodel", rig, CalibFileFormat::kMrcal); });
    EXPECT_NE(w.find(std::string(modelTypeName(t)) + " has no exact mrcal form"), std::string::npos) << w;
    EXPECT_NE(w.find("SPLINED_STEREOGRAPHIC is not written yet"), std::string::npos) << w;
  }
  Rig mei = exactRig(ModelType::kMei);
  mei.cameras[0].model.xi = 0.7;
  EXPECT_NE(errorOf([&] { writeCalibrationFile(d / "no.cameramodel", mei, CalibFileFormat::kMrcal); })
                .find("mei has no exact mrcal form"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(d / "no.cameramodel"));
}

}  // namespace
}  // namespace fslab

// EuRoC folders (core/io/euroc.h; docs/formats.md, "convert — recordings"): a recording
// written by the project's recorder (core/capture's RecordingWriter, PNG and PGM) goes to
// EuRoC and back with every frame, time and pixel; the layout is what basalt, ORB-SLAM3
// and Kalibr's bagcreater read (one file name per pair, `<t_ns>.png`); sensor.yaml
// projects as OpenCV's cv::fisheye with its K and D; a hand-made folder with unequal cam0
// and cam1 times pairs by nearest time with warnings; and each bad input is a message
// naming the file. Through fslab-cli: exit 2 and no output folder for bad input.
#include "core/io/euroc.h"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/capture/recording_writer.h"
#include "core/io/image_io.h"
#include "core/io/mixed_frame.h"
#include "core/io/recording.h"
#include "core/util/atomic_file.h"
#include "tests/support/files.h"
#include "tests/support/input_error.h"
#include "tests/support/mixed_recording.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::errorOf;
using testing::slurp;

constexpr std::int64_t kT0 = 1'700'000'000'000'000'000;

class Euroc : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(FSLAB_BINARY_DIR) / "io_euroc_test" / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  fs::path dir_;
};

// `n` random pairs recorded by RecordingWriter, 50 ms apart, the right camera `skew_ns`
// after the left; 16-bit images with `deep`.
fs::path record(const fs::path& dir, long n, std::int64_t skew_ns, const std::string& format, bool deep = false) {
  cv::RNG rng(7);
  CaptureSettings s;
  s.source = "synthetic:test";
  s.timestamps = "device";
  RecordingOptions o;
  o.image_format = format;
  RecordingWriter w(dir, s, nullptr, o);
  for (long i = 0; i < n; ++i) {
    StereoFrame f;
    f.index = i;
    f.left.create(24, 32, deep ? CV_16UC1 : CV_8UC1);
    f.right.create(24, 32, deep ? CV_16UC1 : CV_8UC1);
    rng.fill(f.left, cv::RNG::UNIFORM, 0, deep ? 65536 : 256);
    rng.fill(f.right, cv::RNG::UNIFORM, 0, deep ? 65536 : 256);
    f.t_left_ns = kT0 + i * 50'000'000;
    f.t_right_ns = f.t_left_ns + skew_ns;
    EXPECT_TRUE(w.push(f));
  }
  w.finish();
  return dir;
}

double maxDiff(const fs::path& a, const fs::path& b) {
  const cv::Mat x = cv::imread(a.string(), cv::IMREAD_UNCHANGED), y = cv::imread(b.string(), cv::IMREAD_UNCHANGED);
  if (x.empty() || y.empty() || x.size() != y.size() || x.type() != y.type()) return 1e9;
  return cv::norm(x, y, cv::NORM_INF);
}

void expectSameFrames(const Recording& a, const Recording& b) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    EXPECT_EQ(a.frames[i].index, b.frames[i].index) << i;
    EXPECT_EQ(a.frames[i].t_left_ns, b.frames[i].t_left_ns) << i;
    EXPECT_EQ(a.frames[i].t_right_ns, b.frames[i].t_right_ns) << i;
    EXPECT_EQ(maxDiff(a.frames[i].left, b.frames[i].left), 0.0) << i;
    EXPECT_EQ(maxDiff(a.frames[i].right, b.frames[i].right), 0.0) << i;
  }
}

TEST_F(Euroc, ARecordingGoesToEurocAndBackWithEveryFrameTimeAndPixel) {
  for (const char* format : {"png", "pgm"}) {
    for (bool deep : {false, true}) {
      SCOPED_TRACE(std::string(format) + (deep ? " 16-bit" : " 8-bit"));
      const fs::path base = dir_ / (std::string(format) + (deep ? "16" : "8"));
      const Recording rec = readRecording(record(base / "rec", 5, 1234, format, deep));
      fs::create_directories(base / "eu");
      std::vector<Warning> warnings;
      writeEuroc(rec, std::nullopt, base / "eu", {}, &warnings);
      ASSERT_EQ(warnings.size(), 1u);
      EXPECT_EQ(warnings[0].code, "euroc_pair_skew");
      EXPECT_THAT(warnings[0].message, HasSubstr("5 of 5 pairs"));
      EXPECT_THAT(warnings[0].message, HasSubstr("the largest 0.001234 ms, frame 0"));

      const Recording eu = readRecording(base / "eu");  // found by its layout
      EXPECT_EQ(eu.session["layout"], "euroc");
      ASSERT_EQ(eu.read_warnings.size(), 1u);
      EXPECT_EQ(eu.read_warnings[0].code, "euroc_pair_skew");
      expectSameFrames(rec, eu);
      fs::create_directories(base / "back");
      copyRecording(eu, base / "back", {{"source", "test"}});
      expectSameFrames(rec, readRecording(base / "back"));
      EXPECT_EQ(readImageFileHeader(base / "back" / "left" / "000004.png").format, "PNG");
    }
  }
}

// basalt reads cam0/data.csv and opens cam0/data/<name> and cam1/data/<name> (one name),
// ORB-SLAM3 opens <t>.png in both folders, Kalibr's bagcreater stamps each image with its
// name: every pair is filed under its left time; cam1/data.csv keeps the right's own time.
TEST_F(Euroc, TheLayoutIsOneFileNameAPairTheLeftTime) {
  const Recording rec = readRecording(record(dir_ / "rec", 2, 777, "png"));
  fs::create_directories(dir_ / "eu");
  writeEuroc(rec, std::nullopt, dir_ / "eu");
  const std::string t0 = std::to_string(kT0), t1 = std::to_string(kT0 + 50'000'000);
  EXPECT_EQ(slurp(dir_ / "eu/mav0/cam0/data.csv"),
            "#timestamp [ns],filename\n" + t0 + "," + t0 + ".png\n" + t1 + "," + t1 + ".png\n");
  EXPECT_EQ(slurp(dir_ / "eu/mav0/cam1/data.csv"), "#timestamp [ns],filename\n" + std::to_string(kT0 + 777) + "," +
                                                      t0 + ".png\n" + std::to_string(kT0 + 50'000'777) + "," + t1 +
                                                      ".png\n");
  // PNGs are copied byte for byte.
  EXPECT_EQ(slurp(dir_ / "eu/mav0/cam1/data" / (t1 + ".png")), slurp(rec.frames[1].right));
  EXPECT_EQ(testing::namesIn(dir_ / "eu/mav0/cam0/data"), (std::set<std::string>{t0 + ".png", t1 + ".png"}));
  EXPECT_FALSE(fs::exists(dir_ / "eu/mav0/cam0/sensor.yaml"));  // no rig
}

// The numbers of a "key: [a, b, ...]" list of a sensor.yaml (over several lines for T_BS).
std::vector<double> yamlList(const std::string& yaml, const std::string& key) {
  const std::size_t at = yaml.find(key + ": [");
  if (at == std::string::npos) return {};
  const std::size_t open = yaml.find('[', at), close = yaml.find(']', open);
  std::vector<double> v;
  std::string text = yaml.substr(open + 1, close - open - 1);
  for (char& c : text)
    if (c == ',' || c == '\n') c = ' ';
  std::istringstream in(text);
  for (double x; in >> x;) v.push_back(x);
  return v;
}

Rig kannalaBrandtRig(int width, int height) {
  Rig rig;
  for (int k = 0; k < 2; ++k) {
    RigCamera cam;
    cam.name = k ? "right" : "left";
    cam.width = width;
    cam.height = height;
    cam.model.type = ModelType::kKannalaBrandt;
    cam.model.fx = 11.3 + k;
    cam.model.fy = 11.1 + k;
    cam.model.cx = 15.7;
    cam.model.cy = 11.6 - k;
    cam.model.coeffs = {0.021, -0.0063, 0.0011, -0.00017};
    cam.model.max_fov_deg = 200;
    Pose p;
    p.position = Eigen::Vector3d(0.1 + 0.153 * k, 1.2, -0.3 + 0.004 * k);
    p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(3.1 + 0.01 * k, Eigen::Vector3d(0.1, 0.2, 1).normalized()));
    cam.pose = p;
    rig.cameras.push_back(cam);
  }
  return rig;
}

// The pixel cv::fisheye (OpenCV's Kannala-Brandt) gives a point with sensor.yaml's K and D.
Eigen::Vector2d opencvFisheye(const std::string& yaml, const Eigen::Vector3d& point) {
  const std::vector<double> i = yamlList(yaml, "intrinsics"), d = yamlList(yaml, "distortion_coefficients");
  EXPECT_EQ(i.size(), 4u);
  EXPECT_EQ(d.size(), 4u);
  if (i.size() != 4 || d.size() != 4) return {};
  const cv::Matx33d K(i[0], 0, i[2], 0, i[1], i[3], 0, 0, 1);
  std::vector<cv::Point3d> in = {{point.x(), point.y(), point.z()}};
  std::vector<cv::Point2d> out;
  cv::fisheye::projectPoints(in, out, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cv::Vec4d(d[0], d[1], d[2], d[3]));
  return {out[0].x, out[0].y};
}

TEST_F(Euroc, SensorYamlProjectsAsOpenCvFisheyeAndTBsIsCam0FromCamN) {
  const Recording rec = readRecording(record(dir_ / "rec", 3, 0, "png"));
  const Rig rig = kannalaBrandtRig(32, 24);
  fs::create_directories(dir_ / "eu");
  std::vector<Warning> warnings;
  writeEuroc(rec, rig, dir_ / "eu", {}, &warnings);
  EXPECT_TRUE(warnings.empty());
  const std::vector<Eigen::Vector3d> points = {{0.1, -0.2, 1.0}, {0.7, 0.3, 0.5}, {-0.4, 0.9, 0.2}};
  for (int k = 0; k < 2; ++k) {
    const std::string yaml = slurp(dir_ / "eu/mav0" / (k ? "cam1" : "cam0") / "sensor.yaml");
    EXPECT_THAT(yaml, HasSubstr("sensor_type: camera\n"));
    EXPECT_THAT(yaml, HasSubstr("camera_model: pinhole\n"));
    EXPECT_THAT(yaml, HasSubstr("distortion_model: equidistant\n"));
    EXPECT_THAT(yaml, HasSubstr("resolution: [32, 24]\n"));
    EXPECT_THAT(yaml, HasSubstr("rate_hz: 20\n"));
    for (const Eigen::Vector3d& p : points) {
      Eigen::Vector2d ours;
      ASSERT_TRUE(rig.cameras[k].model.project(p, &ours));
      EXPECT_LT((opencvFisheye(yaml, p) - ours).norm(), 1e-9);
    }
    // T_BS maps a point of camN's frame into cam0's, as the rig's poses do.
    const std::vector<double> t = yamlList(yaml, "data");
    ASSERT_EQ(t.size(), 16u);
    const Eigen::Matrix4d T = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(t.data());
    for (const Eigen::Vector3d& p : points) {
      const Eigen::Vector3d in_cam0 = rig.cameras[0].pose->camFromWorld(rig.cameras[k].pose->worldFromCam(p));
      EXPECT_LT(((T * p.homogeneous()).head<3>() - in_cam0).norm(), 1e-12);
    }
  }
}

// A mixed recording is split into its fields; each field's sensor.yaml is the full-frame
// model on the field's rows: a point's field pixel is its full-frame pixel with
// v_field = (v_full - row offset) / 2.
TEST_F(Euroc, AMixedRecordingIsSplitIntoFieldsWithTheFieldsIntrinsics) {
  cv::Mat left(24, 32, CV_8UC1), right(24, 32, CV_8UC1);
  cv::RNG(3).fill(left, cv::RNG::UNIFORM, 0, 256);
  cv::RNG(4).fill(right, cv::RNG::UNIFORM, 0, 256);
  for (bool swap : {false, true}) {
    SCOPED_TRACE(swap ? "swapped fields" : "left field in the even rows");
    const fs::path base = dir_ / (swap ? "swap" : "plain");
    const Recording rec = readRecording(testing::writeMixedRecording(base / "rec", left, right, swap, 3));
    const Rig rig = kannalaBrandtRig(32, 24);
    fs::create_directories(base / "eu");
    writeEuroc(rec, rig, base / "eu");
    const Recording eu = readRecording(base / "eu");
    ASSERT_EQ(eu.frames.size(), 3u);
    EXPECT_EQ(eu.frames[1].t_left_ns, rec.frames[1].t_ns);
    EXPECT_EQ(eu.frames[1].t_right_ns, rec.frames[1].t_ns);
    const Fields fields = splitMixedFrame(cv::imread(rec.frames[1].mixed.string(), cv::IMREAD_UNCHANGED), swap);
    EXPECT_EQ(cv::norm(cv::imread(eu.frames[1].left.string(), cv::IMREAD_UNCHANGED), fields.left, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(cv::imread(eu.frames[1].right.string(), cv::IMREAD_UNCHANGED), fields.right, cv::NORM_INF), 0);
    for (int k = 0; k < 2; ++k) {
      const std::string yaml = slurp(base / "eu/mav0" / (k ? "cam1" : "cam0") / "sensor.yaml");
      EXPECT_THAT(yaml, HasSubstr("resolution: [32, 12]\n"));
      const FieldLayout layout = fieldLayout(k == 0, swap);
      for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.1, -0.2, 1.0), Eigen::Vector3d(-0.5, 0.6, 0.4)}) {
        Eigen::Vector2d full;
        ASSERT_TRUE(rig.cameras[k].model.project(p, &full));
        const Eigen::Vector2d field = opencvFisheye(yaml, p);
        EXPECT_NEAR(field.x(), full.x(), 1e-9);
        EXPECT_NEAR(field.y(), layout.imageRow(full.y()), 1e-9);
      }
    }
  }
}

TEST_F(Euroc, OtherModelsGetNoSensorYamlAndAWarning) {
  const Recording rec = readRecording(record(dir_ / "rec", 2, 0, "png"));
  Rig rig = kannalaBrandtRig(32, 24);
  rig.cameras[1].model.type = ModelType::kDoubleSphere;
  rig.cameras[1].model.xi = -0.2;
  rig.cameras[1].model.alpha = 0.6;
  rig.cameras[1].model.coeffs.clear();
  fs::create_directories(dir_ / "eu");
  std::vector<Warning> warnings;
  writeEuroc(rec, rig, dir_ / "eu", {}, &warnings);
  EXPECT_TRUE(fs::exists(dir_ / "eu/mav0/cam0/sensor.yaml"));
  EXPECT_FALSE(fs::exists(dir_ / "eu/mav0/cam1/sensor.yaml"));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].code, "euroc_no_sensor_yaml");
  EXPECT_THAT(warnings[0].message, HasSubstr("'right' is double_sphere"));
  // A rig whose size is not the images' is refused rather than written wrong.
  fs::create_directories(dir_ / "eu2");
  EXPECT_EQ(errorOf([&] { writeEuroc(rec, kannalaBrandtRig(64, 48), dir_ / "eu2"); }),
            "the rig's camera 'left' is 64x48 px, the recording's left images 32x24 px");
}

// Kalibr, basalt and ORB-SLAM3 key images by time: a clock step or a repeated time cannot
// be written, nor a pair further apart than the tolerance (it would not read back).
TEST_F(Euroc, WritingRefusesTimesThatDoNotIncreaseAndPairsBeyondTheTolerance) {
  const fs::path rec_dir = record(dir_ / "rec", 3, 0, "png");
  Recording rec = readRecording(rec_dir);
  fs::create_directories(dir_ / "eu");
  Recording step = rec;
  step.frames[2].t_left_ns = step.frames[1].t_left_ns;
  EXPECT_THAT(errorOf([&] { writeEuroc(step, std::nullopt, dir_ / "eu"); }),
              HasSubstr((rec_dir / "frames.csv").string() + ": frame 2: t_left_ns " +
                        std::to_string(kT0 + 50'000'000) + " is not after frame 1's"));
  Recording far = rec;
  far.frames[1].t_right_ns += 6'000'000;
  EXPECT_EQ(errorOf([&] { writeEuroc(far, std::nullopt, dir_ / "eu"); }),
            (rec_dir / "frames.csv").string() +
                ": frame 1: the left and right times are 6 ms apart, more than the pairing tolerance (5 ms): "
                "the tools would not see them as a pair");
  EurocOptions wide;
  wide.tolerance_ns = 7'000'000;
  EXPECT_EQ(errorOf([&] { writeEuroc(far, std::nullopt, dir_ / "eu", wide); }), "");
}

// A EuRoC folder written by hand, with cam0 and cam1 times that differ.
void writeCsv(const fs::path& path, const std::string& rows) {
  fs::create_directories(path.parent_path() / "data");
  std::ofstream(path) << "#timestamp [ns],filename\r\n" << rows;
}

TEST_F(Euroc, UnequalTimesPairByNearestWithinTheToleranceAndAreNamed) {
  writeCsv(dir_ / "mav0/cam0/data.csv", "1000,a.png\r\n2000,b.png\r\n3000,c.png\r\n4000,d.png\r\n");
  writeCsv(dir_ / "mav0/cam1/data.csv", "1003,a.png\r\n1990, b1.png\r\n2004,b2.png\r\n3500,x.png\r\n4000,d.png\r\n");
  EurocOptions o;
  o.tolerance_ns = 100;
  const Recording rec = readEuroc(dir_, o);
  ASSERT_EQ(rec.frames.size(), 3u);
  EXPECT_EQ(rec.frames[0].t_right_ns, 1003);
  EXPECT_EQ(rec.frames[1].t_left_ns, 2000);
  EXPECT_EQ(rec.frames[1].t_right_ns, 2004);  // the nearer of 1990 and 2004
  EXPECT_EQ(rec.frames[1].right, dir_ / "mav0/cam1/data/b2.png");
  EXPECT_EQ(rec.frames[2].index, 2);
  EXPECT_EQ(rec.frames[2].t_left_ns, 4000);
  ASSERT_EQ(rec.read_warnings.size(), 2u);
  EXPECT_EQ(rec.read_warnings[0].code, "euroc_pair_skew");
  EXPECT_EQ(rec.read_warnings[0].message,
            "2 of 3 pairs of cam0 and cam1 have unequal times (paired by nearest time within 0.0001 ms); the "
            "largest difference is 0.000004 ms (frame 1); t_left_ns and t_right_ns keep each camera's time");
  EXPECT_EQ(rec.read_warnings[1].code, "euroc_unpaired");
  EXPECT_EQ(rec.read_warnings[1].message,
            "rows without a partner within 0.0001 ms are left out: 1 of cam0, 2 of cam1; the first is " +
                (dir_ / "mav0/cam1/data.csv").string() + ": line 3 (1990 ns)");
  // recordingWarnings names them as `floor --recording` and the app print them.
  EXPECT_EQ(recordingWarnings(rec).size(), 2u);
  // The mav0 folder itself reads the same (Kalibr's bagcreater is given it).
  EXPECT_EQ(readEuroc(dir_ / "mav0", o).frames.size(), 3u);
  // Nothing within the tolerance: refused, naming both ranges.
  o.tolerance_ns = 0;
  writeCsv(dir_ / "mav0/cam1/data.csv", "1500,a.png\r\n");
  EXPECT_EQ(errorOf([&] { readEuroc(dir_, o); }),
            (dir_ / "mav0/cam0/data.csv").string() +
                ": no row has a cam1 row within 0 ms (cam0 1000 to 4000 ns, cam1 1500 to 1500 ns)");
}

TEST_F(Euroc, BadDataCsvIsNamedByFileAndLine) {
  const std::string f = "cam0/data.csv";
  EXPECT_EQ(errorOf([&] { parseEurocCsv("#h\n5,a.png\n5,b.png\n", f); }),
            f + ": line 3: timestamp: 5 is not after line 2's 5 (the times must increase: the tools key the images by "
                "them)");
  EXPECT_EQ(errorOf([&] { parseEurocCsv("9,a.png\n3,b.png\n", f); }),
            f + ": line 2: timestamp: 3 is not after line 1's 9 (the times must increase: the tools key the images by "
                "them)");
  EXPECT_EQ(errorOf([&] { parseEurocCsv("5,../../etc/passwd\n", f); }),
            f + ": line 1: filename: '../../etc/passwd' leaves the folder ('..')");
  EXPECT_EQ(errorOf([&] { parseEurocCsv("5,/etc/passwd\n", f); }),
            f + ": line 1: filename: '/etc/passwd' is absolute; names are relative to data/");
  EXPECT_EQ(errorOf([&] { parseEurocCsv("5,\n", f); }), f + ": line 1: filename: empty");
  EXPECT_EQ(errorOf([&] { parseEurocCsv("5\n", f); }),
            f + ": line 1: expected 2 fields '<timestamp [ns]>,<filename>'");
  EXPECT_EQ(errorOf([&] { parseEurocCsv("5,a.png,x\n", f); }),
            f + ": line 1: expected 2 fields '<timestamp [ns]>,<filename>'");
  EXPECT_EQ(errorOf([&] { parseEurocCsv("-5,a.png\n", f); }),
            f + ": line 1: timestamp: -5 is not in 0..9223372036854775807 ns");
  EXPECT_EQ(errorOf([&] { parseEurocCsv("9223372036854775808,a.png\n", f); }),
            f + ": line 1: timestamp: 9223372036854775808 is not in 0..9223372036854775807 ns");
  EXPECT_EQ(errorOf([&] { parseEurocCsv("1.5e9,a.png\n", f); }),
            f + ": line 1: timestamp: not a whole number of ns: '1.5e9'");
  // What the ASL datasets hold reads: CRLF, a header, spaces after the comma, no final newline.
  const std::vector<EurocRow> rows = parseEurocCsv("#timestamp [ns],filename\r\n7, 7.png\r\n\r\n8,sub/8.png", f);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].file, "7.png");
  EXPECT_EQ(rows[1].t_ns, 8);
  EXPECT_EQ(rows[1].line, 4);
  EXPECT_EQ(parseEurocCsv(eurocCsv(rows), f).back().file, "sub/8.png");
}

TEST_F(Euroc, AFolderWithoutCam1OrRowsIsRefused) {
  writeCsv(dir_ / "mav0/cam0/data.csv", "1000,a.png\n");
  EXPECT_EQ(errorOf([&] { readRecording(dir_); }),
            (dir_ / "mav0/cam1/data.csv").string() +
                ": cannot open: no such file (a recording is stereo: the EuRoC folder needs cam0 and cam1)");
  writeCsv(dir_ / "mav0/cam1/data.csv", "");
  EXPECT_EQ(errorOf([&] { readRecording(dir_); }),
            (dir_ / "mav0/cam1/data.csv").string() + ": holds no rows (one '<t_ns>,<file>' a line after the header)");
  EXPECT_EQ(errorOf([&] { readEuroc(dir_ / "mav0/cam0"); }),
            (dir_ / "mav0/cam0").string() + ": not a EuRoC folder (no mav0/cam0/data.csv)");
}

// Images are opened when copied: a missing one and one of another size are named.
TEST_F(Euroc, AMissingImageOrOneOfAnotherSizeIsNamed) {
  writeCsv(dir_ / "in/mav0/cam0/data.csv", "1000,a.png\n2000,b.png\n");
  writeCsv(dir_ / "in/mav0/cam1/data.csv", "1000,a.png\n2000,b.png\n");
  const cv::Mat small(12, 16, CV_8UC1, cv::Scalar(9)), big(12, 17, CV_8UC1, cv::Scalar(9));
  for (const char* cam : {"cam0", "cam1"}) cv::imwrite((dir_ / "in/mav0" / cam / "data/a.png").string(), small);
  cv::imwrite((dir_ / "in/mav0/cam0/data/b.png").string(), small);
  const Recording rec = readRecording(dir_ / "in");
  fs::create_directories(dir_ / "out");
  EXPECT_EQ(errorOf([&] { copyRecording(rec, dir_ / "out", {}); }),
            (dir_ / "in/mav0/cam1/data/b.png").string() + ": cannot open: no such file");
  cv::imwrite((dir_ / "in/mav0/cam1/data/b.png").string(), big);
  fs::remove_all(dir_ / "out");
  fs::create_directories(dir_ / "out");
  EXPECT_EQ(errorOf([&] { copyRecording(rec, dir_ / "out", {}); }),
            (dir_ / "in/mav0/cam1/data/b.png").string() + ": 17x12 px, but " +
                (dir_ / "in/mav0/cam1/data/a.png").string() +
                " (the camera's first image) is 16x12 px: a camera's images must have one size");
}

#ifdef FSLAB_CLI
struct CliRun {
  int code;
  std::string err;
};

CliRun cli(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const int status = std::system((std::string(FSLAB_CLI) + " " + args + " 2>" + err.string() + " >/dev/null").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(err)};
}

// The CLI both ways, on a recording of the project's recorder; floor/objects read the
// EuRoC folder as they read the recording.
TEST_F(Euroc, CliConvertsBothWaysAndDetectsTheLayout) {
  const fs::path rec = record(dir_ / "rec", 4, 250, "pgm");
  const std::string eu = (dir_ / "eu").string(), back = (dir_ / "back").string();
  CliRun r = cli("convert --in " + rec.string() + " --out " + eu, dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("convert: warning euroc_pair_skew: 4 of 4 pairs"));
  EXPECT_THAT(r.err, HasSubstr("convert: recording -> euroc, 4 pairs into " + eu));
  r = cli("convert --in " + eu + " --out " + back, dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("convert: euroc -> recording, 4 pairs into " + back));
  expectSameFrames(readRecording(rec), readRecording(back));
  const Recording b = readRecording(back);
  EXPECT_EQ(b.session["converted_from"], fs::absolute(eu).string());
  // Into a folder that is not empty, or to a calibration format: refused, nothing written.
  r = cli("convert --in " + eu + " --out " + back, dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--out " + back + ": exists and is not empty"));
  r = cli("convert --in " + eu + " --out " + (dir_ / "x").string() + " --out-format kalibr", dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--out-format kalibr: a recording converts to euroc or recording"));
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}

// Each bad input: exit 2, the message names the file, and no output folder (staged, never
// renamed) nor a temporary beside it.
TEST_F(Euroc, CliBadInputExitsWith2AndLeavesNoOutputFolder) {
  const cv::Mat image(12, 16, CV_8UC1, cv::Scalar(5));
  auto make = [&](const std::string& name, const std::string& rows0, const std::string& rows1) {
    const fs::path d = dir_ / name;
    writeCsv(d / "mav0/cam0/data.csv", rows0);
    if (!rows1.empty()) writeCsv(d / "mav0/cam1/data.csv", rows1);
    for (const char* cam : {"cam0", "cam1"})
      for (const char* f : {"a.png", "b.png"}) cv::imwrite((d / "mav0" / cam / "data" / f).string(), image);
    return d;
  };
  const fs::path missing_csv = make("missing_csv", "1,a.png\n", "");
  const fs::path missing_image = make("missing_image", "1,a.png\n2,c.png\n", "1,a.png\n2,b.png\n");
  const fs::path backwards = make("backwards", "2,a.png\n1,b.png\n", "1,a.png\n2,b.png\n");
  const fs::path escape = make("escape", "1,a.png\n2,../../b.png\n", "1,a.png\n2,b.png\n");
  const fs::path sizes = make("sizes", "1,a.png\n2,b.png\n", "1,a.png\n2,b.png\n");
  cv::imwrite((sizes / "mav0/cam0/data/b.png").string(), cv::Mat(13, 16, CV_8UC1, cv::Scalar(5)));
  const std::vector<std::pair<fs::path, std::string>> cases = {
      {missing_csv, (missing_csv / "mav0/cam1/data.csv").string() + ": cannot open: no such file"},
      {missing_image, (missing_image / "mav0/cam0/data/c.png").string() + ": cannot open: no such file"},
      {backwards, (backwards / "mav0/cam0/data.csv").string() + ": line 3: timestamp: 1 is not after"},
      {escape, (escape / "mav0/cam0/data.csv").string() + ": line 3: filename: '../../b.png' leaves the folder"},
      {sizes, (sizes / "mav0/cam0/data/b.png").string() + ": 16x13 px, but "}};
  for (const auto& [in, message] : cases) {
    SCOPED_TRACE(in.filename().string());
    const fs::path out = dir_ / ("out_" + in.filename().string());
    const CliRun r = cli("convert --in " + in.string() + " --out " + out.string(), dir_);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr(message));
    EXPECT_FALSE(fs::exists(out));
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().filename().string().find(".fslab-tmp."), std::string::npos) << e.path();
  }
}
#endif

}  // namespace
}  // namespace fslab

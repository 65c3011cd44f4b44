#include "core/io/euroc.h"

#include <charconv>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>

#include <Eigen/Geometry>

#include "core/io/image_io.h"
#include "core/io/mixed_frame.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/file_checks.h"
#include "core/util/limits.h"

namespace fslab {
namespace fs = std::filesystem;
namespace {

constexpr const char* kCsvHeader = "#timestamp [ns],filename";

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Nanoseconds as milliseconds, exactly and without trailing zeros: "5 ms", "0.001234 ms".
std::string msText(std::int64_t ns) {
  char text[40];
  std::snprintf(text, sizeof text, "%" PRId64 ".%06" PRId64, ns / 1'000'000, ns % 1'000'000);
  std::string s = text;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s + " ms";
}

// A data.csv of `root/camN`: its rows, the file read within the CSV limit.
std::vector<EurocRow> readCameraCsv(const fs::path& root, const char* cam) {
  const fs::path csv = root / cam / "data.csv";
  requireRegularFile(csv);
  limits::checkFileSize(csv, limits::kMaxCsvFileBytes);
  std::vector<EurocRow> rows = parseEurocCsv(readFile(csv), csv.string());
  if (rows.empty()) throw InputError(csv.string() + ": holds no rows (one '<t_ns>,<file>' a line after the header)");
  return rows;
}

struct Pairing {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // rows of cam0, cam1
  std::vector<std::size_t> unpaired0, unpaired1;
};

// Pairs two increasing time series by nearest time within `tol`: a row pairs with the
// other camera's row nearest to it when that row has no nearer partner itself.
Pairing pairRows(const std::vector<EurocRow>& a, const std::vector<EurocRow>& b, std::int64_t tol) {
  Pairing p;
  std::size_t i = 0, j = 0;
  const auto gap = [](std::int64_t x, std::int64_t y) { return x > y ? x - y : y - x; };
  while (i < a.size() && j < b.size()) {
    const std::int64_t d = gap(a[i].t_ns, b[j].t_ns);
    if (d > tol) {
      if (b[j].t_ns < a[i].t_ns) p.unpaired1.push_back(j++);
      else p.unpaired0.push_back(i++);
    } else if (j + 1 < b.size() && gap(a[i].t_ns, b[j + 1].t_ns) < d) {
      p.unpaired1.push_back(j++);
    } else if (i + 1 < a.size() && gap(a[i + 1].t_ns, b[j].t_ns) < d) {
      p.unpaired0.push_back(i++);
    } else {
      p.pairs.emplace_back(i++, j++);
    }
  }
  for (; i < a.size(); ++i) p.unpaired0.push_back(i);
  for (; j < b.size(); ++j) p.unpaired1.push_back(j);
  return p;
}

// "path: line N (t ns)" of a row.
std::string rowText(const fs::path& root, const char* cam, const EurocRow& r) {
  return (root / cam / "data.csv").string() + ": line " + std::to_string(r.line) + " (" + std::to_string(r.t_ns) +
         " ns)";
}

std::string num(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::string list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}

// One camera's sensor.yaml, as the ASL datasets write it. `cam0_from_cam` is T_BS (the
// body is cam0); absent when the rig has no poses to relate the cameras.
std::string sensorYaml(const RigCamera& cam, int width, int height, double fy, double cy,
                       const std::vector<double>& coeffs, const std::optional<Eigen::Isometry3d>& cam0_from_cam,
                       std::optional<double> rate_hz, const std::string& comment) {
  std::string y = "# General sensor definitions.\nsensor_type: camera\ncomment: " + comment + "\n\n";
  if (cam0_from_cam) {
    const Eigen::Matrix4d T = cam0_from_cam->matrix();
    y += "# Sensor extrinsics wrt. the body-frame: the body is cam0 (no IMU).\nT_BS:\n  cols: 4\n  rows: 4\n  data: [";
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) y += num(T(r, c)) + (c < 3 ? ", " : r < 3 ? ",\n         " : "]\n");
    }
    y += "\n";
  }
  y += "# Camera specific definitions.\n";
  if (rate_hz) {
    char text[40];
    std::snprintf(text, sizeof text, "%.6g", *rate_hz);
    y += std::string("rate_hz: ") + text + "\n";
  }
  y += "resolution: [" + std::to_string(width) + ", " + std::to_string(height) + "]\n";
  y += "camera_model: pinhole\n";
  y += "intrinsics: " + list({cam.model.fx, fy, cam.model.cx, cy}) + " #fu, fv, cu, cv\n";
  y += "distortion_model: equidistant\n";
  y += "distortion_coefficients: " + list(coeffs) + "\n";
  return y;
}

Eigen::Isometry3d worldFromCam(const Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = p.orientation.normalized().toRotationMatrix();
  T.translation() = p.position;
  return T;
}

}  // namespace

std::vector<EurocRow> parseEurocCsv(std::string_view text, const std::string& what) {
  std::vector<EurocRow> rows;
  int line_no = 0;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    const std::string_view raw = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
    ++line_no;
    const std::string_view line = trimmed(raw);
    if (line.empty() || line.front() == '#') continue;
    const std::string where = what + ": line " + std::to_string(line_no);
    const std::size_t comma = line.find(',');
    if (comma == std::string_view::npos || line.find(',', comma + 1) != std::string_view::npos) {
      throw InputError(where + ": expected 2 fields '<timestamp [ns]>,<filename>'");
    }
    const std::string_view t = trimmed(line.substr(0, comma));
    const std::string_view file = trimmed(line.substr(comma + 1));
    EurocRow row;
    row.line = line_no;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), row.t_ns);
    if (ec == std::errc::result_out_of_range || (ec == std::errc() && ptr == t.data() + t.size() && row.t_ns < 0)) {
      throw InputError(where + ": timestamp: " + std::string(t) + " is not in 0..9223372036854775807 ns");
    }
    if (ec != std::errc() || ptr != t.data() + t.size() || t.empty()) {
      throw InputError(where + ": timestamp: not a whole number of ns: '" + std::string(t) + "'");
    }
    if (!rows.empty() && row.t_ns <= rows.back().t_ns) {
      throw InputError(where + ": timestamp: " + std::string(t) + " is not after line " +
                       std::to_string(rows.back().line) + "'s " + std::to_string(rows.back().t_ns) +
                       " (the times must increase: the tools key the images by them)");
    }
    if (file.empty()) throw InputError(where + ": filename: empty");
    const fs::path rel{std::string(file)};
    if (rel.has_root_path())
      throw InputError(where + ": filename: '" + std::string(file) + "' is absolute; names are relative to data/");
    for (const auto& part : rel) {
      if (part == "..") throw InputError(where + ": filename: '" + std::string(file) + "' leaves the folder ('..')");
    }
    row.file = std::string(file);
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string eurocCsv(const std::vector<EurocRow>& rows) {
  std::string text = std::string(kCsvHeader) + "\n";
  for (const EurocRow& r : rows) text += std::to_string(r.t_ns) + "," + r.file + "\n";
  return text;
}

std::optional<fs::path> eurocRoot(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir / "mav0" / "cam0" / "data.csv", ec)) return dir / "mav0";
  if (fs::exists(dir / "cam0" / "data.csv", ec)) return dir;
  return std::nullopt;
}

Recording readEuroc(const fs::path& dir, const EurocOptions& options) {
  const std::optional<fs::path> root = eurocRoot(dir);
  if (!root) throw InputError(dir.string() + ": not a EuRoC folder (no mav0/cam0/data.csv)");
  const std::vector<EurocRow> cam0 = readCameraCsv(*root, "cam0");
  if (!fs::exists(*root / "cam1" / "data.csv")) {
    throw InputError((*root / "cam1" / "data.csv").string() +
                     ": cannot open: no such file (a recording is stereo: the EuRoC folder needs cam0 and cam1)");
  }
  const std::vector<EurocRow> cam1 = readCameraCsv(*root, "cam1");
  const Pairing p = pairRows(cam0, cam1, options.tolerance_ns);
  if (p.pairs.empty()) {
    throw InputError((*root / "cam0" / "data.csv").string() + ": no row has a cam1 row within " +
                     msText(options.tolerance_ns) + " (cam0 " + std::to_string(cam0.front().t_ns) + " to " +
                     std::to_string(cam0.back().t_ns) + " ns, cam1 " + std::to_string(cam1.front().t_ns) + " to " +
                     std::to_string(cam1.back().t_ns) + " ns)");
  }
  Recording rec;
  rec.dir = dir;
  rec.session = {{"source", "euroc:" + fs::absolute(*root).string()}, {"layout", "euroc"}};
  std::size_t skewed = 0;
  std::int64_t worst = 0;
  long worst_frame = 0;
  for (const auto& [i, j] : p.pairs) {
    RecordingFrame f;
    f.index = static_cast<long>(rec.frames.size());
    f.t_left_ns = cam0[i].t_ns;
    f.t_right_ns = cam1[j].t_ns;
    f.left = *root / "cam0" / "data" / cam0[i].file;
    f.right = *root / "cam1" / "data" / cam1[j].file;
    const std::int64_t d = std::llabs(f.t_right_ns - f.t_left_ns);
    if (d != 0) ++skewed;
    if (d > worst) worst = d, worst_frame = f.index;
    rec.frames.push_back(std::move(f));
  }
  if (skewed > 0) {
    rec.read_warnings.push_back(
        {"euroc_pair_skew",
         std::to_string(skewed) + " of " + std::to_string(rec.frames.size()) +
             " pairs of cam0 and cam1 have unequal times (paired by nearest time within " +
             msText(options.tolerance_ns) + "); the largest difference is " + msText(worst) + " (frame " +
             std::to_string(worst_frame) + "); t_left_ns and t_right_ns keep each camera's time",
         std::nullopt});
  }
  if (!p.unpaired0.empty() || !p.unpaired1.empty()) {
    std::string m = "rows without a partner within " + msText(options.tolerance_ns) + " are left out: " +
                    std::to_string(p.unpaired0.size()) + " of cam0, " + std::to_string(p.unpaired1.size()) +
                    " of cam1; the first is ";
    const bool first0 = !p.unpaired0.empty() &&
                        (p.unpaired1.empty() || cam0[p.unpaired0.front()].t_ns <= cam1[p.unpaired1.front()].t_ns);
    m += first0 ? rowText(*root, "cam0", cam0[p.unpaired0.front()]) : rowText(*root, "cam1", cam1[p.unpaired1.front()]);
    rec.read_warnings.push_back({"euroc_unpaired", m, std::nullopt});
  }
  return rec;
}

void writeEuroc(const Recording& rec, const std::optional<Rig>& rig, const fs::path& out, const EurocOptions& options,
                std::vector<Warning>* warnings) {
  // The times first: every check that needs no image, before any file is written.
  std::size_t skewed = 0;
  std::int64_t worst = 0;
  long worst_frame = 0;
  for (std::size_t i = 0; i < rec.frames.size(); ++i) {
    const RecordingFrame& f = rec.frames[i];
    const std::int64_t t0 = rec.mixed ? f.t_ns : f.t_left_ns, t1 = rec.mixed ? f.t_ns : f.t_right_ns;
    if (i > 0) {
      const RecordingFrame& g = rec.frames[i - 1];
      const std::int64_t p0 = rec.mixed ? g.t_ns : g.t_left_ns, p1 = rec.mixed ? g.t_ns : g.t_right_ns;
      if (t0 <= p0 || t1 <= p1) {
        const bool left = t0 <= p0;
        const char* column = rec.mixed ? "t_ns" : left ? "t_left_ns" : "t_right_ns";
        throw InputError((rec.dir / "frames.csv").string() + ": frame " + std::to_string(f.index) + ": " + column +
                         " " + std::to_string(left ? t0 : t1) + " is not after frame " + std::to_string(g.index) +
                         "'s " + std::to_string(left ? p0 : p1) +
                         " (a clock step or a repeated time): a EuRoC folder names and keys its images by time, "
                         "which must increase");
      }
    }
    const std::int64_t d = std::llabs(t1 - t0);
    if (d > options.tolerance_ns) {
      throw InputError((rec.dir / "frames.csv").string() + ": frame " + std::to_string(f.index) +
                       ": the left and right times are " + msText(d) + " apart, more than the pairing tolerance (" +
                       msText(options.tolerance_ns) + "): the tools would not see them as a pair");
    }
    if (d != 0) ++skewed;
    if (d > worst) worst = d, worst_frame = f.index;
  }
  if (rec.frames.empty()) throw InputError((rec.dir / "frames.csv").string() + ": the recording holds no frames");
  const bool swap = rec.mixed && recordingSwapFields(rec);
  const fs::path root = out / "mav0";
  for (const char* cam : {"cam0", "cam1"}) {
    std::error_code ec;
    fs::create_directories(root / cam / "data", ec);
    if (ec) throw InputError((root / cam / "data").string() + ": cannot create folder: " + ec.message());
  }
  std::vector<EurocRow> rows0, rows1;
  OneSizeCheck size[2];
  ImageHeader header[2];
  for (const RecordingFrame& f : rec.frames) {
    const std::int64_t t0 = rec.mixed ? f.t_ns : f.t_left_ns, t1 = rec.mixed ? f.t_ns : f.t_right_ns;
    const std::string name = std::to_string(t0) + ".png";  // both cameras: the pair's name
    if (rec.mixed) {
      const cv::Mat mixed = readImage(f.mixed);
      checkMixedFrame(mixed, f.mixed.string());
      header[0] = {"PNG", mixed.cols, mixed.rows};
      size[0].check(header[0], f.mixed);
      const Fields fields = splitMixedFrame(mixed, swap);
      writePngAtomic(root / "cam0" / "data" / name, fields.left);
      writePngAtomic(root / "cam1" / "data" / name, fields.right);
    } else {
      header[0] = copyImageAsPng(f.left, root / "cam0" / "data" / name);
      size[0].check(header[0], f.left);
      header[1] = copyImageAsPng(f.right, root / "cam1" / "data" / name);
      size[1].check(header[1], f.right);
    }
    rows0.push_back({t0, name, 0});
    rows1.push_back({t1, name, 0});
  }
  writeFileAtomic(root / "cam0" / "data.csv", eurocCsv(rows0));
  writeFileAtomic(root / "cam1" / "data.csv", eurocCsv(rows1));
  if (skewed > 0 && warnings) {
    warnings->push_back({"euroc_pair_skew",
                         std::to_string(skewed) + " of " + std::to_string(rec.frames.size()) +
                             " pairs have unequal left and right times (the largest " + msText(worst) + ", frame " +
                             std::to_string(worst_frame) +
                             "): both images are filed under the left time, cam1/data.csv keeps the right's own "
                             "time; basalt, ORB-SLAM3 and Kalibr take each pair at the left time",
                         std::nullopt});
  }
  if (!rig) return;

  // sensor.yaml: the rig's cameras at the images' size (a mixed frame's: its fields').
  const RigCamera* cams[2] = {&rig->left(), &rig->right()};
  std::optional<double> rate_hz;
  if (rec.frames.size() > 1) {
    const RecordingFrame &a = rec.frames.front(), &b = rec.frames.back();
    const double span = 1e-9 * double(rec.mixed ? b.t_ns - a.t_ns : b.t_left_ns - a.t_left_ns);
    rate_hz = double(rec.frames.size() - 1) / span;
  }
  const bool poses = cams[0]->pose && cams[1]->pose;
  for (int k = 0; k < 2; ++k) {
    const RigCamera& cam = *cams[k];
    const int full_w = rec.mixed ? header[0].width : header[k].width;
    const int full_h = rec.mixed ? header[0].height : header[k].height;
    if (cam.width != full_w || cam.height != full_h) {
      throw InputError("the rig's camera '" + cam.name + "' is " + std::to_string(cam.width) + "x" +
                       std::to_string(cam.height) + " px, the recording's " + (k ? "right" : "left") + " images " +
                       (rec.mixed ? "(the mixed frames) " : "") + std::to_string(full_w) + "x" +
                       std::to_string(full_h) + " px");
    }
    const std::optional<std::vector<double>> coeffs = fisheyeCoeffs(cam.model);
    const std::string camN = k ? "cam1" : "cam0";
    if (!coeffs) {
      if (warnings) {
        warnings->push_back({"euroc_no_sensor_yaml",
                             "the rig's camera '" + cam.name + "' is " + std::string(modelTypeName(cam.model.type)) +
                                 ", which the EuRoC sensor.yaml has no form for (pinhole with equidistant "
                                 "distortion: kannala_brandt, equidistant): no " + camN +
                                 "/sensor.yaml; write the calibration with `fslab-cli convert --out-format kalibr` "
                                 "or `basalt`",
                             std::nullopt});
      }
      continue;
    }
    // A field holds every other row: v_field = (v_full - offset) / 2, so fy and cy halve.
    const FieldLayout layout = rec.mixed ? fieldLayout(k == 0, swap) : FieldLayout{};
    const double fy = cam.model.fy / layout.row_step;
    const double cy = layout.imageRow(cam.model.cy);
    const int height = layout.rows(full_h);
    std::optional<Eigen::Isometry3d> cam0_from_cam;
    if (k == 0) cam0_from_cam = Eigen::Isometry3d::Identity();
    else if (poses) cam0_from_cam = worldFromCam(*cams[0]->pose).inverse() * worldFromCam(*cams[1]->pose);
    const std::string comment = "fslab camera '" + cam.name + "' (" + std::string(modelTypeName(cam.model.type)) + ")" +
                                (rec.mixed ? std::string(", the ") + (k ? "right" : "left") +
                                                 " field of the mixed frames"
                                           : std::string());
    writeFileAtomic(root / camN / "sensor.yaml",
                    sensorYaml(cam, full_w, height, fy, cy, *coeffs, cam0_from_cam, rate_hz, comment));
  }
  if (!poses && warnings) {
    warnings->push_back({"euroc_no_extrinsics",
                         "the rig has no poses for '" + cams[0]->name + "' and '" + cams[1]->name +
                             "': cam1/sensor.yaml holds no T_BS",
                         std::nullopt});
  }
}

}  // namespace fslab

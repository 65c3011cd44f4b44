#include "core/calib/colmap_format.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include "core/calib/interop_detail.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/limits.h"

namespace fslab {
namespace fs = std::filesystem;
using namespace interop_detail;

namespace {

// A finite number that is the whole word.
double wordNumber(const std::string& word, const std::string& what) {
  const char* begin = word.c_str();
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(begin, &end);
  if (end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(x)) {
    throw InputError(what + ": '" + word + "' is not a finite number");
  }
  return x;
}

// The models read and their parameter counts.
struct ColmapModel {
  const char* name;
  size_t params;
};
constexpr ColmapModel kColmapModels[] = {{"OPENCV_FISHEYE", 8}, {"OPENCV", 8}, {"FULL_OPENCV", 12}, {"PINHOLE", 4}};

RigCamera readLine(const std::string& line, const std::string& where, std::set<long>* ids) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  if (words.size() < 4) throw InputError(where + "needs CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]");
  const double id = wordNumber(words[0], where + "CAMERA_ID");
  if (id != std::floor(id) || id < 1 || id > 2147483647.0) throw InputError(where + "CAMERA_ID: must be a whole number >= 1");
  if (!ids->insert(static_cast<long>(id)).second) throw InputError(where + "CAMERA_ID " + words[0] + ": repeated");
  const std::string& model = words[1];
  const ColmapModel* known = nullptr;
  for (const ColmapModel& m : kColmapModels) {
    if (model == m.name) known = &m;
  }
  if (!known) {
    throw InputError(where + "MODEL: '" + model + "' is not read (OPENCV_FISHEYE, OPENCV, FULL_OPENCV, PINHOLE)");
  }
  const double w = wordNumber(words[2], where + "WIDTH"), h = wordNumber(words[3], where + "HEIGHT");
  limits::checkImageSize(w, h, where + "WIDTH, HEIGHT");
  if (words.size() - 4 != known->params) {
    throw InputError(where + model + " needs " + std::to_string(known->params) + " parameters, got " +
                     std::to_string(words.size() - 4));
  }
  std::vector<double> p;
  for (size_t i = 4; i < words.size(); ++i) p.push_back(wordNumber(words[i], where + "PARAMS[" + std::to_string(i - 4) + "]"));
  RigCamera cam;
  cam.width = static_cast<int>(w), cam.height = static_cast<int>(h);
  CameraModel& m = cam.model;
  m.fx = p[0], m.fy = p[1], m.cx = p[2] - 0.5, m.cy = p[3] - 0.5;
  if (model == "OPENCV_FISHEYE") {
    m.type = ModelType::kKannalaBrandt;
    m.coeffs.assign(p.begin() + 4, p.end());
  } else {
    m.type = ModelType::kMei;
    m.xi = 0.0;
    m.coeffs = model == "PINHOLE" ? std::vector<double>{0, 0, 0, 0} : std::vector<double>(p.begin() + 4, p.begin() + 8);
    for (size_t i = 8; i < p.size(); ++i) {
      if (p[i] != 0.0) {
        throw InputError(where + "FULL_OPENCV k" + std::to_string(i - 5) + " = " + numberText(p[i]) +
                         ": fslab's pinhole radial-tangential model (mei with xi = 0) has k1, k2, p1, p2 only");
      }
    }
  }
  finishImportedCamera(&cam, where);
  return cam;
}

}  // namespace

Rig readColmapCameras(const fs::path& path, std::vector<Warning>* warnings) {
  limits::checkFileSize(path, limits::kMaxTextFileBytes);
  const std::string text = readFile(path);
  if (text.find('\0') != std::string::npos) throw InputError(path.string() + ": not a text file (holds a NUL byte)");
  std::istringstream lines(text);
  std::set<long> ids;
  Rig rig;
  int number = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = path.string() + ": line " + std::to_string(number) + ": ";
    rig.cameras.push_back(readLine(line, where, &ids));
  }
  if (rig.cameras.empty()) throw InputError(path.string() + ": no camera (a COLMAP cameras.txt has a line per camera)");
  for (size_t i = 0; i < rig.cameras.size(); ++i) rig.cameras[i].name = cameraName(i, rig.cameras.size());
  rig.cameras[0].pose = Pose();
  if (rig.cameras.size() > 1 && warnings) {
    warnings->push_back({"colmap_no_poses",
                         path.string() + ": COLMAP's cameras.txt holds no poses (COLMAP keeps them per image): " +
                         cameraNames(rig) + " are read without their relation, the first camera as the world",
                         std::nullopt});
  }
  return rig;
}

void writeColmapCameras(const fs::path& path, const Rig& rig) {
  if (rig.cameras.empty()) throw InputError("a COLMAP camera list needs a camera, the rig has none");
  std::ostringstream out;
  out << "# Camera list with one line of data per camera:\n";
  out << "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n";
  out << "# Number of cameras: " << rig.cameras.size() << "\n";
  out << "# Written by fslab-cli convert: cameras";
  for (size_t i = 0; i < rig.cameras.size(); ++i) out << " " << i + 1 << " = " << rig.cameras[i].name;
  out << "; cx, cy with COLMAP's (0.5, 0.5) pixel centre\n";
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    const RigCamera& cam = rig.cameras[i];
    const CameraModel& m = cam.model;
    std::string model;
    std::vector<double> d;
    if (const auto k = fisheyeCoeffs(m)) {
      model = "OPENCV_FISHEYE", d = *k;
    } else if (isPinholeRadtan(m)) {
      model = "OPENCV", d = m.coeffs;
    } else {
      throwNoForm(rig, i, "COLMAP", "OPENCV_FISHEYE is kannala_brandt or equidistant, OPENCV is mei with xi = 0");
    }
    std::vector<double> params = {m.fx, m.fy, m.cx + 0.5, m.cy + 0.5};
    params.insert(params.end(), d.begin(), d.end());
    out << i + 1 << " " << model << " " << cam.width << " " << cam.height;
    for (double x : params) out << " " << numberText(x);
    out << "\n";
  }
  writeFileAtomic(path, out.str());
}

}  // namespace fslab

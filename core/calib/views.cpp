#include "core/calib/views.h"

#include <glob.h>

#include <algorithm>
#include <cstdio>

#include "core/calib/point_files.h"
#include "core/io/image_io.h"
#include "core/util/error.h"

namespace fslab {
namespace fs = std::filesystem;

std::vector<fs::path> expandImageArgs(const std::vector<std::string>& args) {
  std::vector<fs::path> out;
  for (const std::string& a : args) {
    if (a.find_first_of("*?[") == std::string::npos) {
      out.emplace_back(a);
      continue;
    }
    glob_t g{};
    const int rc = ::glob(a.c_str(), 0, nullptr, &g);
    if (rc != 0) {
      globfree(&g);
      throw InputError("images '" + a + "': no file matches");
    }
    for (size_t i = 0; i < g.gl_pathc; ++i) out.emplace_back(g.gl_pathv[i]);
    globfree(&g);
  }
  std::sort(out.begin(), out.end());
  return out;
}

Eigen::Vector2i parseImageSize(const std::string& text) {
  int w = 0, h = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &extra) != 2 || w <= 0 || h <= 0) {
    throw InputError("image size '" + text + "': must be WxH with positive integers, e.g. 1280x800");
  }
  return {w, h};
}

namespace {

BoardObservation toObservation(const BoardDetection& d, const BoardSpec& board) {
  BoardObservation o;
  o.pixels = d.pixels;
  o.corner_ids = d.ids;
  for (int id : d.ids) o.board_points.push_back(board.cornerPoint(id));
  return o;
}

// A full checkerboard grid has a 180-degree ambiguity: the detector may number it from
// either end. The two cameras of a roughly parallel rig must agree, so the right grid is
// reversed when its first-to-last direction opposes the left one's.
bool alignRightGrid(const BoardObservation& left, BoardObservation* right, const BoardSpec& board) {
  if (board.kind != BoardSpec::Kind::kCheckerboard || left.empty() || right->empty()) return false;
  const Eigen::Vector2d dl = left.pixels.back() - left.pixels.front();
  const Eigen::Vector2d dr = right->pixels.back() - right->pixels.front();
  if (dl.dot(dr) >= 0.0) return false;
  std::reverse(right->pixels.begin(), right->pixels.end());
  return true;
}

}  // namespace

CalibData detectCalibData(const std::vector<fs::path>& left, const std::vector<fs::path>& right,
                          const BoardSpec& board, const BoardDetectOptions& options,
                          DetectionReport* report, const std::function<void(int, int)>& progress,
                          const std::atomic<bool>* cancel) {
  if (left.empty()) throw InputError("--images-left: no images");
  if (!right.empty() && right.size() != left.size()) {
    throw InputError("--images-right: " + std::to_string(right.size()) + " images but --images-left has " +
                     std::to_string(left.size()) + "; stereo views are pairs");
  }
  DetectionReport local;
  DetectionReport& rep = report ? *report : local;
  CalibData data;
  data.num_cameras = right.empty() ? 1 : 2;
  data.views.resize(left.size());
  const int total = static_cast<int>(left.size() * data.num_cameras);
  int done = 0;
  for (int c = 0; c < data.num_cameras; ++c) {
    const std::vector<fs::path>& files = c == 0 ? left : right;
    for (size_t i = 0; i < files.size(); ++i) {
      if (cancel && cancel->load()) throw Cancelled();
      const cv::Mat grey = readGreyImage(files[i]);
      const Eigen::Vector2i size(grey.cols, grey.rows);
      if (i == 0) {
        data.image_size[c] = size;
        rep.circles[c] = detectImageCircle(grey);
        // Only a centre near the image centre is trusted as the principal point start.
        if (rep.circles[c] && (rep.circles[c]->centre - 0.5 * size.cast<double>()).cwiseAbs().maxCoeff() <
                                  0.15 * size.minCoeff()) {
          data.centre_guess[c] = rep.circles[c]->centre;
          rep.circle_used[c] = true;
        }
      } else if (size != data.image_size[c]) {
        throw InputError(files[i].string() + ": image size " + std::to_string(size.x()) + "x" +
                         std::to_string(size.y()) + " differs from the first image's");
      }
      const BoardDetection d = detectBoard(grey, board, options);
      rep.cameras[c].push_back({files[i].string(), d.found, d.reason, static_cast<int>(d.pixels.size())});
      if (d.found) data.views[i].cameras[c] = toObservation(d, board);
      if (c == 0) data.views[i].name = files[i].filename().string();
      if (progress) progress(++done, total);
    }
  }
  if (data.num_cameras == 2) {
    for (CalibView& v : data.views) {
      if (alignRightGrid(v.cameras[0], &v.cameras[1], board)) rep.right_reordered.push_back(v.name);
    }
  }
  return data;
}

CalibData loadPointFiles(const fs::path& left, const fs::path& right, const fs::path& object,
                         const Eigen::Vector2i& image_size) {
  const auto l = readImagePointFile(left);
  std::vector<std::vector<Eigen::Vector2d>> r;
  if (!right.empty()) r = readImagePointFile(right);
  const auto o = readObjectPointFile(object);
  if (!r.empty() && r.size() != l.size()) {
    throw InputError(right.string() + ": " + std::to_string(r.size()) + " views but " + left.string() +
                     " has " + std::to_string(l.size()));
  }
  if (o.size() != 1 && o.size() != l.size()) {
    throw InputError(object.string() + ": " + std::to_string(o.size()) + " views; needs 1 or " +
                     std::to_string(l.size()) + " (one per view of " + left.string() + ")");
  }
  CalibData data;
  data.num_cameras = r.empty() ? 1 : 2;
  data.image_size = {image_size, image_size};
  for (size_t i = 0; i < l.size(); ++i) {
    const auto& obj = o.size() == 1 ? o[0] : o[i];
    CalibView v;
    v.name = "image_" + std::to_string(i);
    auto fill = [&](const std::vector<Eigen::Vector2d>& px, const fs::path& file, BoardObservation* out) {
      if (px.size() != obj.size()) {
        throw InputError(file.string() + ": image_" + std::to_string(i) + ": " + std::to_string(px.size()) +
                         " points but " + object.string() + " has " + std::to_string(obj.size()));
      }
      out->pixels = px;
      out->board_points = obj;
    };
    fill(l[i], left, &v.cameras[0]);
    if (!r.empty()) fill(r[i], right, &v.cameras[1]);
    data.views.push_back(std::move(v));
  }
  return data;
}

}  // namespace fslab

#include "core/calib/point_files.h"

#include <string>

#include <opencv2/core.hpp>

#include "core/calib/file_storage.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace {

// `what` names the file and node for messages.
void flatten(const cv::FileNode& node, const std::string& what, std::vector<double>* out) {
  if (node.isSeq()) {
    for (cv::FileNodeIterator it = node.begin(); it != node.end(); ++it) flatten(*it, what, out);
  } else if (node.isReal() || node.isInt()) {
    out->push_back(static_cast<double>(node));
  } else if (node.isMap()) {  // opencv-matrix
    const std::vector<double> values = matrixValues(node, what);
    out->insert(out->end(), values.begin(), values.end());
  } else {
    throw InputError(what + ": not a number or a sequence");
  }
}

template <int D>
std::vector<std::vector<Eigen::Matrix<double, D, 1>>> readPoints(const std::filesystem::path& path) {
  cv::FileStorage fs = openStorage(path);
  std::vector<std::vector<Eigen::Matrix<double, D, 1>>> views;
  for (int i = 0;; ++i) {
    const std::string key = "image_" + std::to_string(i);
    cv::FileNode node;
    try {
      node = fs[key];
    } catch (const cv::Exception&) {  // FileStorage asserts that the top level is a map
      throw InputError(path.string() + ": the top level is not a map of image_0, image_1, ...");
    }
    if (node.empty() || node.isNone()) break;
    std::vector<double> v;
    flatten(node, path.string() + ": " + key, &v);
    if (v.empty() || v.size() % D != 0) {
      throw InputError(path.string() + ": " + key + ": " + std::to_string(v.size()) +
                       " numbers, not a multiple of " + std::to_string(D));
    }
    std::vector<Eigen::Matrix<double, D, 1>> pts(v.size() / D);
    for (size_t k = 0; k < pts.size(); ++k) {
      for (int d = 0; d < D; ++d) pts[k](d) = v[k * D + d];
      if (!pts[k].allFinite()) {
        throw InputError(path.string() + ": " + key + ": point " + std::to_string(k) + " is not finite");
      }
    }
    views.push_back(std::move(pts));
  }
  if (views.empty()) throw InputError(path.string() + ": no node image_0");
  return views;
}

}  // namespace

std::vector<std::vector<Eigen::Vector2d>> readImagePointFile(const std::filesystem::path& path) {
  return readStorage(path, [&] { return readPoints<2>(path); });
}

std::vector<std::vector<Eigen::Vector3d>> readObjectPointFile(const std::filesystem::path& path) {
  return readStorage(path, [&] { return readPoints<3>(path); });
}

void writeImagePointFile(const std::filesystem::path& path,
                         const std::vector<std::vector<Eigen::Vector2d>>& views) {
  writeFileAtomic(path, [&](const std::filesystem::path& tmp) {
    // The temporary name keeps the extension, from which FileStorage picks XML or YAML.
    cv::FileStorage fs(tmp.string(), cv::FileStorage::WRITE);
    for (size_t i = 0; i < views.size(); ++i) {
      std::vector<cv::Point2d> pts;
      for (const auto& p : views[i]) pts.emplace_back(p.x(), p.y());
      fs << "image_" + std::to_string(i) << pts;
    }
  });
}

}  // namespace fslab

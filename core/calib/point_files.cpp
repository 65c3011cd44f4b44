#include "core/calib/point_files.h"

#include <string>

#include <opencv2/core.hpp>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/file_checks.h"
#include "core/util/limits.h"

namespace fslab::calib {
namespace {

void flatten(const cv::FileNode& node, std::vector<double>* out) {
  if (node.isSeq()) {
    for (cv::FileNodeIterator it = node.begin(); it != node.end(); ++it) flatten(*it, out);
  } else if (node.isReal() || node.isInt()) {
    out->push_back(static_cast<double>(node));
  } else if (node.isMap()) {  // opencv-matrix
    cv::Mat m;
    node >> m;
    m.convertTo(m, CV_64F);
    m = m.reshape(1, 1).clone();
    out->insert(out->end(), m.begin<double>(), m.end<double>());
  } else {
    throw InputError("not a number or a sequence");
  }
}

template <int D>
std::vector<std::vector<Eigen::Matrix<double, D, 1>>> readPoints(const std::filesystem::path& path) {
  requireRegularFile(path);
  limits::checkFileSize(path, limits::kMaxTextFileBytes);
  cv::FileStorage fs;
  try {
    fs.open(path.string(), cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw InputError(path.string() + ": not an OpenCV FileStorage file: " + e.msg);
  }
  if (!fs.isOpened()) throw InputError(path.string() + ": not an OpenCV FileStorage file");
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
    try {
      flatten(node, &v);
    } catch (const std::exception& e) {
      throw InputError(path.string() + ": " + key + ": " + e.what());
    }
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
  return readPoints<2>(path);
}

std::vector<std::vector<Eigen::Vector3d>> readObjectPointFile(const std::filesystem::path& path) {
  return readPoints<3>(path);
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

}  // namespace fslab::calib

#include "core/calib/detect.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/io/landmarks.h"
#include "core/util/error.h"

namespace fslab {
namespace {

cv::Mat toGrey(const cv::Mat& image) {
  if (image.empty()) throw InputError("detection: empty image");
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  } else {
    grey = image;
  }
  if (grey.depth() != CV_8U) {
    double lo, hi;
    cv::minMaxLoc(grey, &lo, &hi);
    grey.convertTo(grey, CV_8U, hi > lo ? 255.0 / (hi - lo) : 1.0, hi > lo ? -lo * 255.0 / (hi - lo) : 0.0);
  }
  return grey;
}

// Algebraic circle fit (x^2 + y^2 + D x + E y + F = 0, least squares), then geometric
// refinement by Gauss-Newton on the distances.
bool fitCircle(const std::vector<Eigen::Vector2d>& pts, Eigen::Vector2d* c, double* r) {
  if (pts.size() < 3) return false;
  Eigen::MatrixXd A(pts.size(), 3);
  Eigen::VectorXd b(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    A.row(i) << pts[i].x(), pts[i].y(), 1.0;
    b(i) = -pts[i].squaredNorm();
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(b);
  *c = Eigen::Vector2d(-0.5 * s(0), -0.5 * s(1));
  const double r2 = c->squaredNorm() - s(2);
  if (!(r2 > 0.0)) return false;
  *r = std::sqrt(r2);
  for (int it = 0; it < 10; ++it) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jte = Eigen::Vector3d::Zero();
    for (const auto& p : pts) {
      const Eigen::Vector2d d = p - *c;
      const double n = d.norm();
      if (n == 0.0) continue;
      const Eigen::Vector3d J(-d.x() / n, -d.y() / n, -1.0);
      const double e = n - *r;
      JtJ += J * J.transpose(), Jte += J * e;
    }
    const Eigen::Vector3d step = JtJ.ldlt().solve(-Jte);
    if (!step.allFinite()) return false;
    *c += step.head<2>(), *r += step(2);
    if (step.norm() < 1e-9) break;
  }
  return std::isfinite(*r) && *r > 0.0;
}

}  // namespace

std::optional<ImageCircle> detectImageCircle(const cv::Mat& image, const ImageCircleOptions& opt) {
  const cv::Mat grey = toGrey(image);
  cv::Mat blurred;
  cv::medianBlur(grey, blurred, 5);
  int threshold = opt.dark_threshold;
  if (threshold <= 0) {
    // Half of Otsu's split, at least 8: the unexposed border is near black, the scene
    // inside rarely is over large areas.
    cv::Mat dummy;
    const double otsu = cv::threshold(blurred, dummy, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
    threshold = std::max(8, static_cast<int>(0.5 * otsu));
  }
  cv::Mat bright;
  cv::threshold(blurred, bright, threshold, 255, cv::THRESH_BINARY);
  cv::morphologyEx(bright, bright, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {9, 9}));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(bright, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return std::nullopt;
  const auto largest = std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) {
    return cv::contourArea(a) < cv::contourArea(b);
  });
  // Edge points: on the outer contour, away from the image border, and on the convex
  // hull (dark scene content reaching the edge makes dents, the lens edge does not).
  std::vector<cv::Point> hull;
  cv::convexHull(*largest, hull);
  const int margin = 3;
  std::vector<Eigen::Vector2d> edge;
  for (const cv::Point& p : *largest) {
    if (p.x < margin || p.y < margin || p.x >= grey.cols - margin || p.y >= grey.rows - margin) continue;
    if (std::fabs(cv::pointPolygonTest(hull, cv::Point2f(p), true)) > 2.0) continue;
    edge.emplace_back(p.x, p.y);
  }
  if (static_cast<int>(edge.size()) < opt.min_edge_points) return std::nullopt;
  ImageCircle circle;
  if (!fitCircle(edge, &circle.centre, &circle.radius)) return std::nullopt;
  // Drop points far off the circle (remaining dents) and refit once.
  std::vector<Eigen::Vector2d> inliers;
  for (const auto& p : edge) {
    if (std::fabs((p - circle.centre).norm() - circle.radius) < 3.0) inliers.push_back(p);
  }
  if (static_cast<int>(inliers.size()) < opt.min_edge_points ||
      !fitCircle(inliers, &circle.centre, &circle.radius)) {
    return std::nullopt;
  }
  // Angular extent: 1-degree bins hit by edge points.
  std::vector<char> bins(360, 0);
  double sum2 = 0.0;
  for (const auto& p : inliers) {
    const Eigen::Vector2d d = p - circle.centre;
    const int bin = static_cast<int>(std::floor((std::atan2(d.y(), d.x()) + M_PI) * 180.0 / M_PI)) % 360;
    bins[bin] = 1;
    sum2 += std::pow(d.norm() - circle.radius, 2);
  }
  circle.arc_deg = std::count(bins.begin(), bins.end(), 1);
  circle.rms_px = std::sqrt(sum2 / inliers.size());
  circle.edge_points = static_cast<int>(inliers.size());
  // 0.5 px of blur is the edge itself; a threshold of the grey steps puts it about there.
  if (circle.arc_deg < opt.min_arc_deg) return std::nullopt;
  return circle;
}

std::string checkGrid(const std::vector<Eigen::Vector2d>& px, int cols, int rows,
                      const BoardDetectOptions& opt) {
  if (static_cast<int>(px.size()) != cols * rows) return "wrong number of corners";
  const double cos_turn = std::cos(opt.max_step_turn_deg * M_PI / 180.0);
  auto at = [&](int x, int y) { return px[y * cols + x]; };
  auto checkSteps = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) -> bool {
    const double na = a.norm(), nb = b.norm();
    if (!(na > 0.5 && nb > 0.5)) return false;
    if (std::max(na, nb) > opt.max_step_ratio * std::min(na, nb)) return false;
    return a.dot(b) >= cos_turn * na * nb;
  };
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x + 2 < cols; ++x) {
      if (!checkSteps(at(x + 1, y) - at(x, y), at(x + 2, y) - at(x + 1, y))) {
        return "irregular row " + std::to_string(y) + " at corner " + std::to_string(x + 1);
      }
    }
  }
  for (int x = 0; x < cols; ++x) {
    for (int y = 0; y + 2 < rows; ++y) {
      if (!checkSteps(at(x, y + 1) - at(x, y), at(x, y + 2) - at(x, y + 1))) {
        return "irregular column " + std::to_string(x) + " at corner " + std::to_string(y + 1);
      }
    }
  }
  int sign = 0;
  for (int y = 0; y + 1 < rows; ++y) {
    for (int x = 0; x + 1 < cols; ++x) {
      const Eigen::Vector2d a = at(x + 1, y) - at(x, y), b = at(x, y + 1) - at(x, y);
      const int s = a.x() * b.y() - a.y() * b.x() > 0 ? 1 : -1;
      if (sign == 0) sign = s;
      if (s != sign) return "folded grid at cell " + std::to_string(x) + "," + std::to_string(y);
    }
  }
  return "";
}

namespace {

// Refines each corner with a window a fraction of its distance to the nearest neighbour
// (corners shrink toward a fisheye's edge), and rejects the detection if a corner moves
// further than its window.
bool refineCorners(const cv::Mat& grey, const BoardDetectOptions& opt, std::vector<cv::Point2f>* corners,
                   std::string* reason) {
  const int n = static_cast<int>(corners->size());
  for (int i = 0; i < n; ++i) {
    double nearest = HUGE_VAL;
    for (int j = 0; j < n; ++j) {
      if (j != i) nearest = std::min(nearest, cv::norm((*corners)[i] - (*corners)[j]));
    }
    const int win = std::clamp(static_cast<int>(nearest * opt.subpix_window_fraction), 2,
                               std::max(2, opt.subpix_max_half_window));
    std::vector<cv::Point2f> one = {(*corners)[i]};
    cv::cornerSubPix(grey, one, cv::Size(win, win), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.001));
    if (cv::norm(one[0] - (*corners)[i]) > win) {
      *reason = "corner " + std::to_string(i) + " moved off its window in sub-pixel refinement";
      return false;
    }
    (*corners)[i] = one[0];
  }
  return true;
}

BoardDetection detectCheckerboard(const cv::Mat& grey, const BoardSpec& b, const BoardDetectOptions& opt) {
  BoardDetection d;
  const cv::Size pattern(b.cols, b.rows);
  std::vector<cv::Point2f> corners;
  // The classic detector with sub-pixel refinement first, then the sector-based one,
  // which copes better with strong distortion and blur.
  bool found = cv::findChessboardCorners(grey, pattern, corners,
                                         cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
  if (found) found = refineCorners(grey, opt, &corners, &d.reason);
  if (!found || !checkGrid([&] {
        std::vector<Eigen::Vector2d> p;
        for (const auto& c : corners) p.emplace_back(c.x, c.y);
        return p;
      }(), b.cols, b.rows, opt).empty()) {
    corners.clear();
    found = cv::findChessboardCornersSB(grey, pattern, corners,
                                        cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_ACCURACY);
  }
  if (!found || static_cast<int>(corners.size()) != b.numCorners()) {
    d.found = false;
    if (d.reason.empty()) d.reason = "board not found";
    return d;
  }
  for (int i = 0; i < b.numCorners(); ++i) {
    d.ids.push_back(i);
    d.pixels.emplace_back(corners[i].x, corners[i].y);
  }
  d.reason = checkGrid(d.pixels, b.cols, b.rows, opt);
  d.found = d.reason.empty();
  if (!d.found) d.ids.clear(), d.pixels.clear();
  return d;
}

BoardDetection detectCharuco(const cv::Mat& grey, const BoardSpec& b, const BoardDetectOptions& opt) {
  BoardDetection d;
  const auto dict_id = arucoDictionaryFromName(b.dictionary);
  if (!dict_id) throw InputError("board: unknown ArUco dictionary '" + b.dictionary + "'");
  const cv::Ptr<cv::aruco::Dictionary> dict = cv::aruco::getPredefinedDictionary(*dict_id);
  const cv::Ptr<cv::aruco::CharucoBoard> board = cv::aruco::CharucoBoard::create(
      b.cols, b.rows, static_cast<float>(b.square_m), static_cast<float>(b.marker_m), dict);
  std::vector<std::vector<cv::Point2f>> marker_corners, rejected;
  std::vector<int> marker_ids;
  cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  cv::aruco::detectMarkers(grey, dict, marker_corners, marker_ids, params, rejected);
  if (!marker_ids.empty()) {
    cv::Ptr<cv::aruco::Board> generic = board.staticCast<cv::aruco::Board>();
    cv::aruco::refineDetectedMarkers(grey, generic, marker_corners, marker_ids, rejected);
  }
  if (marker_ids.empty()) {
    d.reason = "no ChArUco marker found";
    return d;
  }
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  // Without camera parameters OpenCV places each chessboard corner by a homography of
  // its neighbouring markers (local, so it holds under fisheye distortion), then
  // refines it to sub-pixel.
  cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, grey, board, corners, ids);
  if (static_cast<int>(ids.size()) < opt.min_charuco_corners) {
    d.reason = std::to_string(ids.size()) + " ChArUco corners found, fewer than " +
               std::to_string(opt.min_charuco_corners);
    return d;
  }
  // OpenCV refines with one window for all corners; refine again with per-corner windows
  // that stay inside the white margin around the markers (1/8 of a square on usual boards).
  BoardDetectOptions inner = opt;
  inner.subpix_window_fraction = std::min(opt.subpix_window_fraction, 0.5 * (b.square_m - b.marker_m) / b.square_m);
  if (!refineCorners(grey, inner, &corners, &d.reason)) return d;
  for (size_t i = 0; i < ids.size(); ++i) {
    d.ids.push_back(ids[i]);
    d.pixels.emplace_back(corners[i].x, corners[i].y);
  }
  d.found = true;
  return d;
}

}  // namespace

BoardDetection detectBoard(const cv::Mat& image, const BoardSpec& board, const BoardDetectOptions& opt) {
  const cv::Mat grey = toGrey(image);
  return board.kind == BoardSpec::Kind::kCheckerboard ? detectCheckerboard(grey, board, opt)
                                                      : detectCharuco(grey, board, opt);
}

}  // namespace fslab

#include "core/floor/floor_output.h"

#include <cmath>
#include <cstdio>

namespace fslab {

std::string floorCsvHeader(bool with_frame) {
  return std::string(with_frame ? "frame," : "") + "u,v,valid,disparity,X,Y,Z,height_approx,sigma\n";
}

void appendFloorCsvRows(std::string* out, const std::vector<FloorSample>& samples, std::optional<long> frame) {
  char buf[256];
  for (const FloorSample& s : samples) {
    if (frame) out->append(std::to_string(*frame)).push_back(',');
    if (s.valid) {
      std::snprintf(buf, sizeof buf, "%d,%d,1,%.5f,%.7f,%.7f,%.7f,%.7f,%.7f\n", s.u, s.v, s.disparity,
                    s.point.x(), s.point.y(), s.point.z(), s.height_approx, s.sigma);
    } else {
      std::snprintf(buf, sizeof buf, "%d,%d,0,,,,,,\n", s.u, s.v);
    }
    out->append(buf);
  }
}

std::string heightGridCsv(const HeightGrid& grid) {
  std::string out = "X,Z,count,mean,min,max,std,sigma\n";
  char buf[256];
  for (const HeightCell& c : grid.cells) {
    if (c.count == 0) continue;
    std::snprintf(buf, sizeof buf, "%.7f,%.7f,%d,%.7f,%.7f,%.7f,%.7f,%.7f\n", c.center_xz.x(), c.center_xz.y(),
                  c.count, c.mean, c.min, c.max, c.std, c.sigma);
    out.append(buf);
  }
  return out;
}

std::string floorFramesCsvHeader() { return "frame,t_ns,valid_fraction,pose_rms_px,warnings\n"; }

void appendFloorFramesCsvRow(std::string* out, long frame, std::int64_t t_ns, double valid_fraction,
                             std::optional<double> pose_rms_px, const std::vector<Warning>& warnings) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%ld,%lld,%.6f,", frame, static_cast<long long>(t_ns), valid_fraction);
  out->append(buf);
  if (pose_rms_px) {
    std::snprintf(buf, sizeof buf, "%.4f", *pose_rms_px);
    out->append(buf);
  }
  out->append(",").append(warningCodes(warnings)).push_back('\n');
}

cv::Mat disparityImage(const cv::Mat& disparity, int search_range) {
  cv::Mat out(disparity.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < disparity.rows; ++v) {
    const float* d = disparity.ptr<float>(v);
    auto* o = out.ptr<unsigned char>(v);
    for (int u = 0; u < disparity.cols; ++u) {
      if (!std::isfinite(d[u])) continue;
      const long g = 128 + std::lround(d[u] * 127.0 / search_range);
      o[u] = static_cast<unsigned char>(std::clamp(g, 1L, 255L));
    }
  }
  return out;
}

}  // namespace fslab

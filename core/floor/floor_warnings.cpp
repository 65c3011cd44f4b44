#include "core/floor/floor_warnings.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace fslab {
namespace {

std::string fixed(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

size_t matchesAtSearchRange(const std::vector<FloorSample>& samples, int search_range) {
  size_t n = 0;
  for (const FloorSample& s : samples) n += s.valid && std::abs(s.disparity) >= search_range;
  return n;
}

std::vector<Warning> floorWarnings(const FloorResult& result, const FloorParams& params,
                                   std::optional<double> pose_rms_px, std::optional<long> frame) {
  const FloorWarningLimits& limits = params.warnings;
  std::vector<Warning> out;
  size_t valid = 0;
  for (const FloorSample& s : result.samples) valid += s.valid;
  const size_t samples = result.samples.size();
  if (valid == 0 || result.valid_fraction < limits.min_valid_fraction) {
    out.push_back({"low_match",
                   std::to_string(valid) + "/" + std::to_string(samples) + " samples matched (" +
                       percentText(result.valid_fraction) + ", below " + percentText(limits.min_valid_fraction) +
                       "): check the poses (landmarks), the exposure of both cameras and corr_thresh",
                   frame});
  }
  if (pose_rms_px && *pose_rms_px > limits.max_pose_rms_px) {
    out.push_back({"high_pose_rms",
                   "the pose's rms over its landmarks is " + fixed(*pose_rms_px, 2) + " px (above " +
                       fixed(limits.max_pose_rms_px, 2) + " px): the heights hang on a pose that fits badly; "
                       "check the landmarks and the rig's calibration",
                   frame});
  }
  const int range = params.searchRangePx();
  const size_t at_range = matchesAtSearchRange(result.samples, range);
  if (valid > 0 && double(at_range) / valid > limits.max_at_range_fraction) {
    out.push_back({"at_search_range",
                   std::to_string(at_range) + " of " + std::to_string(valid) + " matches (" +
                       percentText(double(at_range) / valid) + ") are at the search range's end (+-" +
                       std::to_string(range) + " px = +-" + fixed(params.max_height, 3) +
                       " m): heights there may be cut off; raise max_height",
                   frame});
  }
  return out;
}

}  // namespace fslab

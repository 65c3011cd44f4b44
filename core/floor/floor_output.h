// Output files of the floor pipeline (spec, "Floor-height output"): the heights CSV, the
// world-grid CSV and the disparity image of the floor-plane rectification paper, Fig. 8(c). The CLI and the GUI's
// export both write through these, so their files are identical for the same inputs.
#pragma once

#include <filesystem>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/floor/heights.h"
#include "core/io/report.h"

namespace fslab {

// Header `u,v,valid,disparity,X,Y,Z,height_approx,sigma` (with a leading `frame` column
// when `frame` is given); sigma is the 1-sigma uncertainty of Y (heights.h). Numbers:
// metres with 7 decimals (0.1 um), disparity with 5.
std::string floorCsvHeader(bool with_frame);
void appendFloorCsvRows(std::string* out, const std::vector<FloorSample>& samples,
                        std::optional<long> frame = std::nullopt);
// Header `X,Z,count,mean,min,max,std,sigma` (sigma: of the mean, heights.h); one row per
// cell with at least one sample.
std::string heightGridCsv(const HeightGrid& grid);

// The per-frame CSV of a recording (`--frames-out`): header
// `frame,t_ns,valid_fraction,pose_rms_px,warnings`; pose_rms_px empty without a pose
// refinement, warnings the codes joined by ';' (empty: none).
std::string floorFramesCsvHeader();
void appendFloorFramesCsvRow(std::string* out, long frame, std::int64_t t_ns, double valid_fraction,
                             std::optional<double> pose_rms_px, const std::vector<Warning>& warnings);

// grey = 128 + round(disparity * 127 / D), 0 where there is no match.
cv::Mat disparityImage(const cv::Mat& disparity, int search_range);

}  // namespace fslab

// Test support: a recording of one camera's mixed frames (spec, "Recording": frames.csv
// with header index,t_ns,mixed and the raw frames in mixed/), made from a stereo pair as a
// mixed camera would see it — the left camera's field from `left`'s rows, the right's from
// `right`'s. Written here independently of core/io/mixed_frame so the tests check it.
#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace fslab::testing {

// `frames` identical frames 100 ms apart; session.json is `session` with "mixed": true and
// "swap_fields" (the left camera in the odd rows when true).
inline std::filesystem::path writeMixedRecording(const std::filesystem::path& dir, const cv::Mat& left,
                                                 const cv::Mat& right, bool swap_fields, int frames,
                                                 nlohmann::json session = nlohmann::json::object()) {
  cv::Mat mixed(left.size(), left.type());
  for (int row = 0; row < left.rows; ++row)
    ((row % 2 == 0) != swap_fields ? left : right).row(row).copyTo(mixed.row(row));
  std::filesystem::create_directories(dir / "mixed");
  std::ofstream csv(dir / "frames.csv");
  csv << "index,t_ns,mixed\n";
  for (int i = 0; i < frames; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "mixed/%06d.png", i);
    cv::imwrite((dir / name).string(), mixed);
    csv << i << "," << 1'700'000'000'000'000'000LL + i * 100'000'000LL << "," << name << "\n";
  }
  session["mixed"] = true;
  session["swap_fields"] = swap_fields;
  std::ofstream(dir / "session.json") << session.dump(2);
  return dir;
}

}  // namespace fslab::testing

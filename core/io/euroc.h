// The EuRoC / ASL dataset layout (docs/formats.md, "EuRoC folder"), as Kalibr's
// bagcreater, basalt's EuRoC reader and ORB-SLAM3's EuRoC examples take it:
//
//   mav0/cam0/data.csv     "#timestamp [ns],filename", then rows "<t_ns>,<file>"
//   mav0/cam0/data/<file>  the images (fslab writes <t_ns>.png)
//   mav0/cam0/sensor.yaml  optional: sensor_type, T_BS, rate_hz, resolution, camera_model,
//                          intrinsics, distortion_model, distortion_coefficients
//   mav0/cam1/...          the same for the second camera
//
// basalt and ORB-SLAM3 take a pair as the two files of one name (cam1/data/<t0>.png beside
// cam0/data/<t0>.png), Kalibr's bagcreater stamps each image with its file name. So fslab
// files a stereo pair under the left camera's time in both folders and keeps the right
// camera's own time in cam1/data.csv's timestamp column: every tool then sees the pairs,
// and reading the folder back gives both times as recorded. Reading pairs cam0 and cam1
// rows by their timestamps, nearest within a tolerance, and names each pair that is not
// exact and each row left without a partner as a warning.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/recording.h"
#include "core/io/report.h"
#include "core/io/rig.h"

namespace fslab {

struct EurocOptions {
  // Two rows of cam0 and cam1 further apart than this are not a pair: reading leaves them
  // unpaired (a warning), writing refuses the recording (its pair would not read back).
  // The capture's pairing tolerance (core/capture/pairing.h).
  std::int64_t tolerance_ns = 5'000'000;
};

// One row of a camera's data.csv.
struct EurocRow {
  std::int64_t t_ns = 0;
  std::string file;  // as written, relative to the camera's data/ folder
  int line = 0;      // 1-based, for messages
};

// The rows of a data.csv's text. Lines starting with '#' (the header) and empty lines are
// skipped, a '\r' before the newline and spaces around a field are dropped. Throws
// InputError "<what>: line N: ..." for a row without two fields, a timestamp that is not a
// whole number of ns from 0 to 2^63 - 1, a timestamp not above the previous row's (the
// tools key images by it), and a file name that is empty, absolute or holds '..'.
std::vector<EurocRow> parseEurocCsv(std::string_view text, const std::string& what);

// A data.csv's text: the header "#timestamp [ns],filename", then one "<t_ns>,<file>" line a
// row (as the ASL datasets are written, but with '\n' line ends).
std::string eurocCsv(const std::vector<EurocRow>& rows);

// The mav0 folder of a EuRoC dataset: `dir/mav0` when it holds cam0/data.csv, `dir` itself
// when it does (a mav0 folder given as it is to Kalibr); nullopt otherwise.
std::optional<std::filesystem::path> eurocRoot(const std::filesystem::path& dir);

// A EuRoC folder as a stereo recording: cam0 is the left camera, cam1 the right; frame i
// is the i-th pair in time order (index i), t_left_ns and t_right_ns the two rows' times.
// Pairs are by nearest timestamp within options.tolerance_ns; the pairs that are not exact
// ("euroc_pair_skew": how many, the largest difference) and the rows without a partner
// ("euroc_unpaired": how many of each camera, the first) are the recording's
// read_warnings. session is {"source": "euroc:<dir>", "layout": "euroc"}. Throws
// InputError naming the file and line for a missing or bad data.csv (parseEurocCsv), a
// dataset without cam1 or without a pair. Images are not opened here (copyRecording
// checks each).
Recording readEuroc(const std::filesystem::path& dir, const EurocOptions& options = {});

// Writes `recording` as a EuRoC folder into `out` (which must exist): mav0/cam0 and cam1
// as above. A stereo pair is filed under its left time; a mixed frame is split into its
// fields (core/io/mixed_frame.h), both at the frame's time, and the rig's models become the
// fields' (fy / 2, cy' = (cy - row offset) / 2: exact for the field's rows). Images are
// copied as they are when PNG, others (PGM) re-encoded as PNG, every pixel kept. With
// `rig` (stereo: "left", "right"), each camera whose model is kannala_brandt or equidistant
// gets a sensor.yaml (pinhole intrinsics, equidistant distortion, as Kalibr writes it; T_BS
// = cam0_from_camN, the body being cam0 as no IMU is there); another model gets none, with
// the warning "euroc_no_sensor_yaml". Pairs whose times differ are the warning
// "euroc_pair_skew" (how many, the largest). Throws InputError naming the frame for times
// that do not increase (a clock step, a repeated time: the files would collide), a pair
// further apart than options.tolerance_ns, a missing or bad image (naming it), and a
// camera's images of different sizes.
void writeEuroc(const Recording& recording, const std::optional<Rig>& rig, const std::filesystem::path& out,
                const EurocOptions& options = {}, std::vector<Warning>* warnings = nullptr);

}  // namespace fslab

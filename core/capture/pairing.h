// Stereo pairing by timestamp: left and right frames become a pair when their timestamps
// differ by at most a tolerance. Each camera delivers its frames in time order, so when
// the two oldest waiting frames are further apart than the tolerance, the older one can
// never find a partner any more (the other camera's later frames are later still): it is
// dropped and counted as unpaired. A camera that goes silent leaves the other camera's
// frames waiting; at most `max_pending` wait, older ones are dropped and counted.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

#include <opencv2/core.hpp>

namespace fslab {

// One camera's frame as a backend delivers it.
struct MonoFrame {
  cv::Mat image;
  std::int64_t t_ns = 0;          // the source's clock (frame_source.h), epoch ns
  std::int64_t device_t_ns = 0;   // the camera's own timestamp (its clock, may be anything)
  std::int64_t host_t_ns = 0;     // host time of arrival, epoch ns
  std::uint64_t frame_id = 0;     // the camera's frame counter (GigE block id, V4L2 sequence)
  bool complete = true;
};

struct PairingOptions {
  std::int64_t tolerance_ns = 5'000'000;  // half a period at 100 fps
  std::size_t max_pending = 16;           // frames one camera may be ahead of the other
};

enum class Side { Left = 0, Right = 1 };

class StereoPairer {
 public:
  explicit StereoPairer(PairingOptions options = {}) : options_(options) {}

  // Adds a complete frame of one camera (frames of one camera in time order).
  void push(Side side, MonoFrame frame);
  // The oldest pair that is complete, if any.
  std::optional<std::pair<MonoFrame, MonoFrame>> next();
  // Drops what waits for a partner (counted as unpaired), e.g. when a camera is lost.
  void flush();

  long pairs() const { return pairs_; }
  long unpaired(Side side) const { return unpaired_[static_cast<int>(side)]; }
  std::int64_t skewMaxNs() const { return skew_max_ns_; }
  double skewMeanNs() const { return pairs_ ? skew_sum_ns_ / pairs_ : 0.0; }
  const PairingOptions& options() const { return options_; }

 private:
  void match();

  PairingOptions options_;
  std::deque<MonoFrame> waiting_[2];
  std::deque<std::pair<MonoFrame, MonoFrame>> ready_;
  long pairs_ = 0;
  long unpaired_[2] = {0, 0};
  std::int64_t skew_max_ns_ = 0;
  double skew_sum_ns_ = 0;
};

// Frames a camera's counter skipped between two consecutive frames: 0 for consecutive
// ids. GigE Vision 16-bit block ids wrap from 65535 to 1 (0 is never used); a counter that
// went backwards otherwise (the camera restarted) counts as no gap, and so does a 16-bit
// id more than kGigeIdHalfRange ahead (a restarted counter or a broken id, seen from
// Aravis's fake camera when it was sent packets while setting up its stream).
// A frame that arrived late (resent or reordered) is no gap: see isLateFrame().
std::uint64_t framesMissedBetween(std::uint64_t previous_id, std::uint64_t id, bool gige_16bit);

// `id` is at most kLateFrameWindow ids before `previous_id` (across the GigE wrap too): a
// frame that arrived late, which must not become the last id (the next in-order frame
// would otherwise look like a jump of a whole counter period). Further back is a camera
// that restarted its counter.
inline constexpr std::uint64_t kLateFrameWindow = 64;
inline constexpr std::uint64_t kGigeIdHalfRange = 0x7FFF;
bool isLateFrame(std::uint64_t previous_id, std::uint64_t id, bool gige_16bit);

}  // namespace fslab

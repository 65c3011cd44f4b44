// Replaying a recording folder as a frame source: frames, timestamps and indices exactly
// as recorded. With `realtime` the frames come at the recording's own timing (frame k
// is due (t_k - t_0) after the first pop); otherwise as fast as they are popped.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>

#include "core/capture/frame_source.h"

namespace fslab {

struct ReplayOptions {
  bool realtime = false;
  bool loop = false;                  // start again after the last frame
  std::optional<bool> swap_fields;    // mixed recordings: override session.json's
};

// Reads frames.csv at once (InputError naming the file and line); images on each pop.
std::unique_ptr<FrameSource> makeReplaySource(const std::filesystem::path& dir, ReplayOptions options = {});

}  // namespace fslab

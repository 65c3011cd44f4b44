#include "core/capture/pairing.h"

#include <cstdlib>

namespace fslab {

void StereoPairer::push(Side side, MonoFrame frame) {
  auto& q = waiting_[static_cast<int>(side)];
  // Keep time order even if a backend delivers two frames out of order.
  auto it = q.end();
  while (it != q.begin() && std::prev(it)->t_ns > frame.t_ns) --it;
  q.insert(it, std::move(frame));
  match();
  for (int s = 0; s < 2; ++s) {
    while (waiting_[s].size() > options_.max_pending) {
      waiting_[s].pop_front();
      ++unpaired_[s];
    }
  }
}

void StereoPairer::match() {
  auto& l = waiting_[0];
  auto& r = waiting_[1];
  while (!l.empty() && !r.empty()) {
    const std::int64_t d = l.front().t_ns - r.front().t_ns;
    if (std::llabs(d) <= options_.tolerance_ns) {
      const std::int64_t skew = std::llabs(d);
      skew_max_ns_ = std::max(skew_max_ns_, skew);
      skew_sum_ns_ += static_cast<double>(skew);
      ++pairs_;
      ready_.emplace_back(std::move(l.front()), std::move(r.front()));
      l.pop_front();
      r.pop_front();
    } else if (d < 0) {
      l.pop_front();
      ++unpaired_[0];
    } else {
      r.pop_front();
      ++unpaired_[1];
    }
  }
}

std::optional<std::pair<MonoFrame, MonoFrame>> StereoPairer::next() {
  if (ready_.empty()) return std::nullopt;
  auto p = std::move(ready_.front());
  ready_.pop_front();
  return p;
}

void StereoPairer::flush() {
  for (int s = 0; s < 2; ++s) {
    unpaired_[s] += static_cast<long>(waiting_[s].size());
    waiting_[s].clear();
  }
}

bool isLateFrame(std::uint64_t previous_id, std::uint64_t id, bool gige_16bit) {
  std::uint64_t back = 0;
  if (id <= previous_id) {
    back = previous_id - id;
  } else if (gige_16bit && id <= 0xFFFF && previous_id >= 1) {
    back = (0xFFFF - id) + previous_id;  // id .. 65535, then 1 .. previous_id
  } else {
    return false;
  }
  return back <= kLateFrameWindow;
}

std::uint64_t framesMissedBetween(std::uint64_t previous_id, std::uint64_t id, bool gige_16bit) {
  if (isLateFrame(previous_id, id, gige_16bit)) return 0;
  // A 16-bit counter that jumps forward by more than half its range is no run of lost
  // frames (that would be over half an hour at 30 fps between two frames): the counter
  // was restarted, or the id is broken. Serial-number arithmetic, as RFC 1982.
  if (gige_16bit && id > previous_id && id - previous_id > kGigeIdHalfRange) return 0;
  if (id > previous_id) return id - previous_id - 1;
  if (gige_16bit && previous_id > 0xF000 && id < 0x1000) return (0xFFFF - previous_id) + (id - 1);
  return 0;
}

}  // namespace fslab

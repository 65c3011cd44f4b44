// Live floor heights for the GUI: every parameter change runs the floor frame task
// (core/tasks/floor_frame.h, as `fslab-cli floor` runs each frame) on a worker thread (its
// own JobController, so it never blocks the window or the scene loader), dense, with the
// world grid, for the views. Requests are coalesced latest-wins
// (ui/common/latest_runner.h): while a computation runs only the newest request is
// remembered, and it runs when the current one is done; the ones in between are dropped,
// never queued.
//
// The pipeline keeps its sampling maps between runs and rebuilds them only when the
// target area, height_resolution or patch_size change (floor_pipeline.h).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <QMetaType>
#include <QObject>
#include <QString>

#include "core/floor/floor_pipeline.h"
#include "core/io/floor_params.h"
#include "core/io/landmarks.h"
#include "core/io/report.h"
#include "core/io/rig.h"
#include "core/pose/detect_and_refine.h"
#include "ui/common/latest_runner.h"

namespace fslab::ui {

// One finished computation: the parameters it ran with and what it produced.
struct FloorComputation {
  FloorParams params;
  FloorResult result;
  // With pose tracking: the rig with the poses this frame was measured with (refined from
  // its landmarks, starting from the previous frame's), or why the refinement failed (the
  // previous poses were used).
  std::optional<Rig> tracked_rig;
  double pose_rms_px = 0;
  std::string pose_error;
  // The frame's warnings (core/floor/floor_warnings.h), as `fslab-cli floor` gives them.
  std::vector<Warning> warnings;
};

class FloorController : public QObject {
  Q_OBJECT

 public:
  explicit FloorController(QObject* parent = nullptr);
  ~FloorController() override;

  // The stereo pair and rig to measure; drops any pending request and the cached maps.
  // Nothing is computed until request(). With `fields`, left and right are the two fields
  // of one camera's mixed frame (FloorPipeline::processFields).
  void setInput(const cv::Mat& left, const cv::Mat& right, const Rig& rig, bool fields = false,
                bool swap_fields = false);
  bool hasInput() const { return input_ != nullptr; }
  // A new pair for the same rig (a live or recorded frame; fields if the input's were):
  // the maps and the latest result stay, so the next request only rectifies and matches.
  // Needs an input.
  void setImages(const cv::Mat& left, const cv::Mat& right);

  // Pose tracking (the floor-plane rectification paper, section II, as `fslab-cli floor --recording` with landmarks):
  // before each computation the rig's poses are refined from the landmarks' markers found
  // in the frame, starting from the last frame's poses. Off with empty landmarks. Setting
  // it restarts from the input's rig.
  void setTracking(const Landmarks& landmarks);
  bool tracking() const { return tracker_ != nullptr; }

  bool busy() const { return runner_.busy(); }
  bool hasPending() const { return runner_.hasPending(); }
  // Runs completed so far, and requests dropped because a newer one replaced them.
  int completedRuns() const { return runner_.succeededRuns(); }
  int droppedRequests() const { return runner_.droppedRequests(); }

  // The latest successful computation, if any.
  const std::shared_ptr<const FloorComputation>& latest() const { return latest_; }

  // "psize 4.21 mm · rectified 381x476 px · valid 92.3 % · maps 120 / rectify 3 / match 80 / heights 2 ms"
  static QString statusLine(const FloorComputation& c);

 public slots:
  void request(const fslab::FloorParams& params);

 signals:
  void computing(const fslab::FloorParams& params);
  void resultReady(std::shared_ptr<const fslab::ui::FloorComputation> computation);
  void failed(const QString& message);
  // No computation running and none pending.
  void idle();

 private:
  struct Input;
  using Runner = LatestRunner<FloorParams, FloorComputation>;
  // The job for `params` over the input, tracker and pipeline as they are now.
  Runner::Job prepare(const FloorParams& params);

  std::shared_ptr<const Input> input_;
  Landmarks tracking_landmarks_;
  // Used by one job at a time (jobs run one after another); replaced, never shared, when
  // the input or the landmarks change.
  std::shared_ptr<PoseTracker> tracker_;
  std::shared_ptr<FloorPipeline> pipeline_;
  std::shared_ptr<const FloorComputation> latest_;
  Runner runner_;  // last: destroyed (its worker waited for) first
};

}  // namespace fslab::ui

Q_DECLARE_METATYPE(fslab::FloorParams)
Q_DECLARE_METATYPE(std::shared_ptr<const fslab::ui::FloorComputation>)

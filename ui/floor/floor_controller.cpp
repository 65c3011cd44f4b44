#include "ui/floor/floor_controller.h"

#include "core/floor/floor_warnings.h"
#include "core/tasks/floor_frame.h"
#include "ui/common/job_controller.h"
#include "core/tasks/workspace.h"

namespace fslab::ui {

struct FloorController::Input {
  cv::Mat left, right;
  bool fields = false, swap_fields = false;
  Rig rig;  // a stereo rig (checked by setInput); tracking starts from it
};

FloorController::FloorController(QObject* parent)
    : QObject(parent),
      pipeline_(std::make_shared<FloorPipeline>()),
      runner_(tr("Floor heights"), [this](const FloorParams& params) { return prepare(params); },
              [this]() { emit idle(); }) {
  qRegisterMetaType<std::shared_ptr<const fslab::ui::FloorComputation>>();
  qRegisterMetaType<fslab::FloorParams>();
  connect(runner_.jobs(), &JobController::failed, this, [this](const QString&, const QString& message) {
    emit failed(message);
  });
}

FloorController::~FloorController() = default;

void FloorController::setInput(const cv::Mat& left, const cv::Mat& right, const Rig& rig, bool fields,
                               bool swap_fields) {
  auto input = std::make_shared<Input>();
  input->left = left;
  input->right = right;
  input->fields = fields;
  input->swap_fields = swap_fields;
  // Throws InputError for a rig that is not a stereo rig.
  rig.left();
  rig.right();
  input->rig = rig;
  input_ = std::move(input);
  setTracking(tracking_landmarks_);
  // Results of an older rig still being computed are dropped when they arrive.
  runner_.reset();
  latest_.reset();
  // A running job keeps the old pipeline; the new input gets fresh maps.
  pipeline_ = std::make_shared<FloorPipeline>();
}

void FloorController::setTracking(const Landmarks& landmarks) {
  tracking_landmarks_ = landmarks;
  tracker_.reset();
  if (landmarks.landmarks.empty() || !input_) return;
  tracker_ = std::make_shared<PoseTracker>(input_->rig, landmarks);
}

void FloorController::setImages(const cv::Mat& left, const cv::Mat& right) {
  if (!input_) return;
  auto input = std::make_shared<Input>(*input_);
  input->left = left;
  input->right = right;
  input_ = std::move(input);
}

void FloorController::request(const FloorParams& params) {
  if (!input_) return;
  runner_.request(params);
}

FloorController::Runner::Job FloorController::prepare(const FloorParams& params) {
  auto input = input_;
  auto pipeline = pipeline_;
  auto tracker = tracker_;
  emit computing(params);
  return {
      [input, pipeline, tracker, params](const JobContext&) {
        // The frame as `fslab-cli floor` runs it (core/tasks/floor_frame.h), dense with
        // the world grid; a pose that fails on a frame keeps the last poses.
        FloorFrame frame{input->left, input->right, input->fields, input->swap_fields, std::nullopt, nullptr};
        FloorFrameOptions options;
        options.run.dense = true;
        options.run.grid = true;
        options.keep_poses_on_failure = true;
        FloorFrameResult r = runFloorFrame(*pipeline, tracker.get(), input->rig, frame, params, options);
        FloorComputation c;
        c.params = params;
        c.result = std::move(r.floor);
        if (tracker) c.tracked_rig = std::move(r.rig);
        c.pose_rms_px = r.pose ? r.pose->rms_px : 0.0;
        c.pose_error = std::move(r.pose_error);
        c.warnings = r.warnings();  // the pose's, then the floor's: as the CLI's report
        return c;
      },
      // Only for the current rig (runner_.reset() in setInput). A newer frame of the same
      // rig does not drop it (live frames arrive faster than they are measured).
      [this](FloorComputation& c) {
        latest_ = std::make_shared<const FloorComputation>(std::move(c));
        emit resultReady(latest_);
      }};
}

QString FloorController::statusLine(const FloorComputation& c) {
  const FloorResult& r = c.result;
  const FloorTimings& t = r.timings;
  return tr("psize %1 mm · rectified %2x%3 px · valid %4 % · maps %5 / rectify %6 / match %7 / "
            "heights %8 ms")
      .arg(r.rect->psize() * 1000.0, 0, 'f', 2)
      .arg(r.rect->width())
      .arg(r.rect->height())
      .arg(r.valid_fraction * 100.0, 0, 'f', 1)
      .arg(t.maps_ms, 0, 'f', 0)
      .arg(t.rectify_ms, 0, 'f', 0)
      .arg(t.match_ms, 0, 'f', 0)
      .arg(t.heights_ms, 0, 'f', 0) +
         (c.warnings.empty() ? QString() : tr(" · %n warning(s)", "", static_cast<int>(c.warnings.size())));
}

}  // namespace fslab::ui

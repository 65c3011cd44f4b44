#include "ui/floor_controller.h"

#include "core/tasks/floor_frame.h"
#include "ui/job_controller.h"

namespace fslab::ui {

struct FloorController::Input {
  cv::Mat left, right;
  bool fields = false, swap_fields = false;
  Rig rig;  // a stereo rig (checked by setInput); tracking starts from it
  int generation = 0;  // setInput() count: results of an older rig are dropped
};

FloorController::FloorController(QObject* parent)
    : QObject(parent), jobs_(new JobController(this)), pipeline_(std::make_shared<FloorPipeline>()) {
  qRegisterMetaType<std::shared_ptr<const fslab::ui::FloorComputation>>();
  qRegisterMetaType<fslab::FloorParams>();
  connect(jobs_, &JobController::failed, this, [this](const QString&, const QString& message) {
    emit failed(message);
  });
  // finished() follows success, failure and cancellation alike: the next request runs then.
  connect(jobs_, &JobController::finished, this, [this]() { startNext(); });
}

FloorController::~FloorController() = default;

bool FloorController::busy() const { return jobs_->busy(); }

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
  input->generation = input_ ? input_->generation + 1 : 0;
  input_ = std::move(input);
  setTracking(tracking_landmarks_);
  if (pending_) ++dropped_;
  pending_.reset();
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
  if (pending_) ++dropped_;
  pending_ = params;
  if (!jobs_->busy()) startNext();
}

void FloorController::startNext() {
  if (!pending_ || !input_) {
    if (!jobs_->busy()) emit idle();
    return;
  }
  const FloorParams params = *pending_;
  pending_.reset();
  auto input = input_;
  auto pipeline = pipeline_;
  auto tracker = tracker_;
  emit computing(params);
  jobs_->start<FloorComputation>(
      tr("Floor heights"),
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
        c.warnings = std::move(r.floor_warnings);
        return c;
      },
      [this, input](FloorComputation& c) {
        ++completed_;
        // Computed for a rig since replaced: dropped. A newer frame of the same rig does
        // not drop it (live frames arrive faster than they are measured).
        if (!input_ || input->generation != input_->generation) return;
        latest_ = std::make_shared<const FloorComputation>(std::move(c));
        emit resultReady(latest_);
      });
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

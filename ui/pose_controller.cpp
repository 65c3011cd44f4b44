#include "ui/pose_controller.h"

#include "ui/job_controller.h"

namespace fslab::ui {

PoseController::PoseController(QObject* parent)
    : QObject(parent), jobs_(new JobController(this)) {
  connect(jobs_, &JobController::failed, this,
          [this](const QString&, const QString& message) { emit failed(message); });
}

PoseController::~PoseController() = default;

bool PoseController::busy() const { return jobs_->busy(); }

bool PoseController::solve(const Rig& rig, const Landmarks& landmarks,
                           const ObservationSet& observations, const PoseOptions& options) {
  // The worker gets its own copies: the GUI may change its data while the solve runs.
  return jobs_->start<std::shared_ptr<const PoseResult>>(
      tr("Solving pose"),
      [rig, landmarks, observations, options](const JobContext&) {
        return std::make_shared<const PoseResult>(
            refineRigPose(rig, landmarks, observations, options));
      },
      [this](std::shared_ptr<const PoseResult>& result) {
        latest_ = result;
        emit solved();
      });
}

}  // namespace fslab::ui

#include "ui/pose/pose_controller.h"

#include "ui/common/job_controller.h"

namespace fslab::ui {
namespace {

// What the worker hands back: a result, accepted or (with its message) rejected.
struct Outcome {
  std::shared_ptr<const PoseResult> result;
  QString rejection;
};

}  // namespace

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
  return jobs_->start<Outcome>(
      tr("Solving pose"),
      [rig, landmarks, observations, options](const JobContext&) {
        try {
          return Outcome{std::make_shared<const PoseResult>(refineRigPose(rig, landmarks, observations, options)),
                         QString()};
        } catch (const PoseRejected& e) {
          return Outcome{std::make_shared<const PoseResult>(e.result()), QString::fromStdString(e.what())};
        }
      },
      [this](Outcome& outcome) {
        if (!outcome.rejection.isEmpty()) {
          rejected_ = outcome.result;
          emit rejected(outcome.rejection);
          return;
        }
        rejected_.reset();
        latest_ = outcome.result;
        emit solved();
      });
}

}  // namespace fslab::ui

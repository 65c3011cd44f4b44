// The rig pose solve for the GUI: refineRigPose (core/pose/pose_estimator.h) on a worker
// thread, with its own JobController so it never waits behind the scene loader or the
// floor computation. One solve at a time; a request while one runs is refused.
//
// Three outcomes: solved() (latest() holds an accepted result), rejected() (the solve ran
// but its fit is not good: rejectedResult() holds it for showing, never for use; the
// core's PoseRejected) and failed() (nothing to show: too few landmarks, bad data).
#pragma once

#include <memory>

#include <QObject>
#include <QString>

#include "core/io/landmarks.h"
#include "core/io/rig.h"
#include "core/pose/pose_estimator.h"

namespace fslab::ui {

class JobController;

class PoseController : public QObject {
  Q_OBJECT

 public:
  explicit PoseController(QObject* parent = nullptr);
  ~PoseController() override;

  bool busy() const;
  // The latest accepted solve, if any.
  const std::shared_ptr<const PoseResult>& latest() const { return latest_; }
  // The latest solve, if it was rejected (reset by the next accepted one).
  const std::shared_ptr<const PoseResult>& rejectedResult() const { return rejected_; }

  // Starts a solve; false (nothing started) while one runs.
  bool solve(const Rig& rig, const Landmarks& landmarks, const ObservationSet& observations,
             const PoseOptions& options);

 signals:
  void solved();  // latest() holds the result
  // The fit was rejected: the core's message (cameras, inliers, rms, what to do).
  void rejected(const QString& message);
  // InputError and anything else the solve throws, as its message.
  void failed(const QString& message);

 private:
  JobController* jobs_;
  std::shared_ptr<const PoseResult> latest_;
  std::shared_ptr<const PoseResult> rejected_;
};

}  // namespace fslab::ui

// The rig pose solve for the GUI: refineRigPose (core/pose/pose_estimator.h) on a worker
// thread, with its own JobController so it never waits behind the scene loader or the
// floor computation. One solve at a time; a request while one runs is refused.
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
  // The latest successful solve, if any.
  const std::shared_ptr<const PoseResult>& latest() const { return latest_; }

  // Starts a solve; false (nothing started) while one runs.
  bool solve(const Rig& rig, const Landmarks& landmarks, const ObservationSet& observations,
             const PoseOptions& options);

 signals:
  void solved();  // latest() holds the result
  // InputError and anything else the solve throws, as its message.
  void failed(const QString& message);

 private:
  JobController* jobs_;
  std::shared_ptr<const PoseResult> latest_;
};

}  // namespace fslab::ui

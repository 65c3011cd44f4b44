// Objects above the background (Yamaguchi's chapter) for the GUI: every parameter change
// runs the objects frame task (core/tasks/objects_frame.h) on a worker thread (its own
// JobController), as `fslab-cli objects` runs it — a task over the rig and ObjectsParams,
// setBackground() from the empty scene's frames, run() of the frame. Requests are
// coalesced latest-wins (ui/common/latest_runner.h): while a computation runs only the
// newest request is remembered and runs next; the ones in between are dropped, never
// queued.
//
// The correction maps and the background depend on most parameters, so a request with new
// parameters builds a new pipeline (maps, background, frame: ~1–2 s at the demo's 960²);
// a new frame (setFrame) with unchanged parameters reuses it and only measures the frame.
//
//   auto* objects = new ObjectsController(this);
//   connect(objects, &ObjectsController::resultReady, view, &View::show);
//   loadObjectsDemo(jobs, objects, ObjectsParams{});   // or objects->setInput(...); request(p)
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <QMetaType>
#include <QObject>
#include <QString>

#include "core/io/report.h"
#include "core/io/rig.h"
#include "core/objects/objects_params.h"
#include "core/objects/objects_pipeline.h"
#include "core/synth/truth.h"
#include "ui/common/latest_runner.h"

namespace fslab::ui {

struct ObjectsPipelineCache;
struct ObjectsRun;

// What is measured: the rig, one or more frames of the empty scene, and the frame.
struct ObjectsInput {
  Rig rig;
  std::vector<FrameImages> background;
  FrameImages frame;
  bool swap_fields = false;  // mixed frames: left camera in the odd rows
};

// One finished computation: the parameters it ran with and what it produced, with the
// numbers of the CLI's report (rectified size, step, background coverage).
struct ObjectsComputation {
  ObjectsParams params;
  ObjectsResult result;
  int rectified_width = 0, rectified_height = 0;
  double rect_step_deg = 0;
  double background_filled_fraction = 0;
  double background_ms = 0;  // maps and background of this run; 0 when reused
  // The frame's and the background's warnings (core/objects/objects_warnings.h).
  std::vector<Warning> warnings;
};

class ObjectsController : public QObject {
  Q_OBJECT

 public:
  explicit ObjectsController(QObject* parent = nullptr);
  ~ObjectsController() override;

  // What to measure; drops any pending request, the cached pipeline and the latest
  // result. Nothing is computed until request(). A result of an older input that is still
  // being computed is discarded when it arrives.
  void setInput(ObjectsInput input);
  bool hasInput() const { return input_ != nullptr; }
  const std::shared_ptr<const ObjectsInput>& input() const { return input_; }
  // A new frame for the same rig and background (a live or recorded frame): the latest
  // result stays, and the next request with unchanged parameters only measures the frame.
  void setFrame(FrameImages frame);

  bool busy() const { return runner_.busy(); }
  bool hasPending() const { return runner_.hasPending(); }
  // Runs completed so far (successful or not), and requests dropped because a newer one
  // replaced them.
  int completedRuns() const { return runner_.succeededRuns() + runner_.failedRuns(); }
  int droppedRequests() const { return runner_.droppedRequests(); }
  const std::shared_ptr<const ObjectsComputation>& latest() const { return latest_; }

  // "6 objects · rectified 961x961 px, 0.177°/px · 249187 points · background covers 97.0 % ·
  //  ms: maps + background 960, rectify 4, match 202, triangulate 19, extract 166, total 1352"
  static QString statusLine(const ObjectsComputation& c);

 public slots:
  void request(const fslab::ObjectsParams& params);
  // Stops the running computation at its next stage boundary and drops the pending one.
  void cancel();

 signals:
  void computing(const fslab::ObjectsParams& params);
  void progress(double fraction);
  void resultReady(std::shared_ptr<const fslab::ui::ObjectsComputation> computation);
  void failed(const QString& message);
  void cancelled();
  // No computation running and none pending.
  void idle();

 private:
  using Runner = LatestRunner<ObjectsParams, ObjectsRun>;
  // The job for `params` over the input and the cached pipeline as they are now.
  Runner::Job prepare(const ObjectsParams& params);

  std::shared_ptr<const ObjectsInput> input_;
  std::shared_ptr<ObjectsPipelineCache> cached_;  // the last run's pipeline, for setFrame()
  std::shared_ptr<const ObjectsComputation> latest_;
  Runner runner_;  // last: destroyed (its worker waited for) first
};

// The demo of Yamaguchi's chapter: the built-in "road" scene (six objects and shadow patches) and
// "road-background" (the empty road) rendered through the road rig, and the road's truth.
struct ObjectsDemo {
  ObjectsInput input;
  std::vector<ObjectTruth> truths;
};
// Renders both scenes (a few seconds at 960²). `progress(fraction)` may be null.
ObjectsDemo renderObjectsDemo(const std::function<void(double)>& progress = nullptr);

// Renders the demo on `jobs` (progress and cancel through it); when done, calls
// `loaded(demo)` if given (e.g. to show the truths in the panel), feeds `controller`
// (setInput) and requests `params`. Returns false, doing nothing, while `jobs` is busy.
// `controller` must outlive the job (delete `jobs` first, or with the same parent).
bool loadObjectsDemo(JobController* jobs, ObjectsController* controller, const ObjectsParams& params,
                     std::function<void(const ObjectsDemo&)> loaded = {});

}  // namespace fslab::ui

Q_DECLARE_METATYPE(fslab::ObjectsParams)
Q_DECLARE_METATYPE(std::shared_ptr<const fslab::ui::ObjectsComputation>)

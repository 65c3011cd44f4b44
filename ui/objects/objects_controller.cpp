#include "ui/objects/objects_controller.h"

#include <chrono>

#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "core/tasks/objects_frame.h"
#include "core/util/timing.h"
#include "ui/common/job_controller.h"

namespace fslab::ui {

// A pipeline with its background, for the parameters it was built from; setInput() drops
// it, so it always belongs to the current rig and background.
struct ObjectsPipelineCache {
  nlohmann::json params;
  std::unique_ptr<ObjectsFrameTask> task;
};

// What a job hands back: the computation, and the pipeline to keep for the next frame.
struct ObjectsRun {
  ObjectsComputation computation;
  std::shared_ptr<ObjectsPipelineCache> cached;
};

ObjectsController::ObjectsController(QObject* parent)
    : QObject(parent),
      runner_(tr("Objects"), [this](const ObjectsParams& params) { return prepare(params); },
              [this]() { emit idle(); }) {
  qRegisterMetaType<std::shared_ptr<const fslab::ui::ObjectsComputation>>();
  qRegisterMetaType<fslab::ObjectsParams>();
  JobController* jobs = runner_.jobs();
  connect(jobs, &JobController::progress, this, &ObjectsController::progress);
  connect(jobs, &JobController::failed, this, [this](const QString&, const QString& message) { emit failed(message); });
  connect(jobs, &JobController::cancelled, this, &ObjectsController::cancelled);
}

ObjectsController::~ObjectsController() = default;

void ObjectsController::setInput(ObjectsInput input) {
  input_ = std::make_shared<const ObjectsInput>(std::move(input));
  // Results of an older input still being computed are dropped when they arrive.
  runner_.reset();
  latest_.reset();
  cached_.reset();
}

void ObjectsController::setFrame(FrameImages frame) {
  if (!input_) return;
  auto input = std::make_shared<ObjectsInput>(*input_);
  input->frame = std::move(frame);
  input_ = std::move(input);
}

void ObjectsController::request(const ObjectsParams& params) {
  if (!input_) return;
  runner_.request(params);
}

void ObjectsController::cancel() { runner_.cancel(); }

ObjectsController::Runner::Job ObjectsController::prepare(const ObjectsParams& params) {
  const std::shared_ptr<const ObjectsInput> input = input_;
  std::shared_ptr<ObjectsPipelineCache> reuse = cached_;
  emit computing(params);
  return {
      [input, reuse, params](const JobContext& ctx) {
        ObjectsRun run;
        nlohmann::json key = objectsParamsToJson(params);
        // The same parameters (and, as setInput() drops the cache, the same rig and
        // background): the maps and the background are still right.
        const bool same = reuse && reuse->params == key;
        run.cached = same ? reuse : std::make_shared<ObjectsPipelineCache>();
        if (!same) {
          // As `fslab-cli objects` (core/tasks/objects_frame.h): the pipeline, then the
          // background from the empty scene.
          const auto t0 = std::chrono::steady_clock::now();
          run.cached->params = std::move(key);
          run.cached->task = std::make_unique<ObjectsFrameTask>(input->rig, params, input->swap_fields);
          ctx.setProgress(0.05);
          ctx.throwIfCancelled();
          run.cached->task->setBackground(input->background);
          run.computation.background_ms = msSince(t0);
          ctx.setProgress(0.5);
          ctx.throwIfCancelled();
        }
        ObjectsFrameTask& task = *run.cached->task;
        ObjectsFrameResult r = task.run(input->frame, std::nullopt);
        ObjectsComputation& c = run.computation;
        c.params = params;
        c.result = std::move(r.result);
        c.rectified_width = r.rectified_width;
        c.rectified_height = r.rectified_height;
        c.rect_step_deg = r.rect_step_deg;
        c.background_filled_fraction = r.background_filled_fraction;
        c.warnings = task.backgroundWarnings();
        for (Warning& w : r.warnings) c.warnings.push_back(std::move(w));
        ctx.setProgress(1.0);
        return run;
      },
      // Only for the current input (runner_.reset() in setInput). A newer frame of the
      // same input does not drop it (live frames arrive faster than they are measured).
      [this](ObjectsRun& run) {
        cached_ = run.cached;
        latest_ = std::make_shared<const ObjectsComputation>(std::move(run.computation));
        emit resultReady(latest_);
      }};
}

QString ObjectsController::statusLine(const ObjectsComputation& c) {
  const ObjectsTimings& t = c.result.timings;
  return tr("%1 objects · rectified %2x%3 px, %4°/px · %5 points · background covers %6 % · ms: "
            "maps + background %7, rectify %8, match %9, triangulate %10, extract %11, total %12")
      .arg(c.result.objects.size())
      .arg(c.rectified_width)
      .arg(c.rectified_height)
      .arg(c.rect_step_deg, 0, 'f', 3)
      .arg(c.result.measurement.cloud.size())
      .arg(c.background_filled_fraction * 100.0, 0, 'f', 1)
      .arg(c.background_ms, 0, 'f', 0)
      .arg(t.rectify_ms, 0, 'f', 0)
      .arg(t.match_ms, 0, 'f', 0)
      .arg(t.triangulate_ms, 0, 'f', 0)
      .arg(t.extract_ms, 0, 'f', 0)
      .arg(t.total_ms + c.background_ms, 0, 'f', 0);
}

ObjectsDemo renderObjectsDemo(const std::function<void(double)>& progress) {
  const Scene road = builtinScene("road");
  const Scene empty = builtinScene("road-background");
  // Each scene is half of the work.
  auto half = [&progress](double offset) -> std::function<void(double)> {
    if (!progress) return nullptr;
    return [&progress, offset](double f) { progress(offset + 0.5 * f); };
  };
  const RenderedScene bg = renderScene(empty, half(0.0));
  const RenderedScene r = renderScene(road, half(0.5));
  ObjectsDemo demo;
  demo.input.rig = r.rig;
  demo.input.background = {FrameImages::pair(bg.left, bg.right, "road-background")};
  demo.input.frame = FrameImages::pair(r.left, r.right, "road");
  demo.truths = objectTruths(road);
  return demo;
}

bool loadObjectsDemo(JobController* jobs, ObjectsController* controller, const ObjectsParams& params,
                     std::function<void(const ObjectsDemo&)> loaded) {
  return jobs->start<ObjectsDemo>(
      QObject::tr("Rendering the road scene"),
      [](const JobContext& ctx) { return renderObjectsDemo(ctx.progressCallback()); },
      [controller, params, loaded = std::move(loaded)](ObjectsDemo& demo) {
        if (loaded) loaded(demo);
        controller->setInput(demo.input);
        controller->request(params);
      });
}

}  // namespace fslab::ui

#include "core/tasks/objects_frame.h"

#include <cmath>

#include "core/io/json_reader.h"
#include "core/objects/objects_warnings.h"
#include "core/util/error.h"

namespace fslab {

ObjectsPipeline ObjectsFrameTask::make(const Rig& rig, const ObjectsParams& params, bool swap_fields,
                                       const std::string& context) {
  try {
    return ObjectsPipeline(rig, params, swap_fields);
  } catch (const InputError& e) {  // the parameters and the rig together: name both
    if (context.empty()) throw;
    rethrowWithPrefix(e, context);
  }
}

ObjectsFrameTask::ObjectsFrameTask(const Rig& rig, const ObjectsParams& params, bool swap_fields,
                                   const std::string& context)
    : pipeline_(make(rig, params, swap_fields, context)) {}

void ObjectsFrameTask::setBackground(const std::vector<FrameImages>& frames) {
  pipeline_.setBackground(frames);
  background_warnings_ = fslab::backgroundWarnings(pipeline_.background(), pipeline_.params());
}

ObjectsFrameResult ObjectsFrameTask::run(const FrameImages& frame, std::optional<long> index) {
  ObjectsFrameResult r;
  r.result = pipeline_.process(frame);
  r.rectified_width = pipeline_.rectification().width();
  r.rectified_height = pipeline_.rectification().height();
  r.rect_step_deg = pipeline_.rectification().stepRad() * 180.0 / M_PI;
  r.background_filled_fraction = pipeline_.background().filledFraction();
  r.warnings = objectsWarnings(r.result, pipeline_.params(), index);
  return r;
}

}  // namespace fslab

#include "ui/objects/objects_export.h"

#include "core/objects/objects_output.h"
#include "core/util/atomic_file.h"

namespace fslab::ui {

void exportObjectsCsv(const ObjectsComputation& c, const std::filesystem::path& path) {
  writeFileAtomic(path, objectsCsv(c.result.objects));
}

void exportLabelledCloudPly(const ObjectsComputation& c, const std::filesystem::path& path) {
  writeLabelledCloudPly(path, c.result.measurement.cloud, c.result.labels);
}

}  // namespace fslab::ui

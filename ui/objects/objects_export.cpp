#include "ui/objects/objects_export.h"

#include "core/objects/objects_output.h"

namespace fslab::ui {

void exportObjects(const ExportSpec<ObjectsExportSource>& spec, const ObjectsComputation& c,
                   const std::filesystem::path& path) {
  const std::string csv = objectsCsv(c.result.objects);
  spec.writeAt(ObjectsExportSource{c.result, csv}, path);
}

void exportObjects(const std::string& id, const ObjectsComputation& c, const std::filesystem::path& path) {
  exportObjects(exportSpec(objectsExports(), id), c, path);
}

}  // namespace fslab::ui

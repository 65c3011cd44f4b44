// The GUI's objects exports: the rows of the exports table (core/tasks/exports.h,
// objectsExports()) written for the latest computation, through the writers `fslab-cli
// objects` uses for one pair or mixed frame (--out, --points-out), so they are
// byte-identical for the same inputs and parameters. Each write is atomic; errors are
// InputError naming the path.
#pragma once

#include <filesystem>
#include <string>

#include "core/tasks/exports.h"
#include "ui/objects/objects_controller.h"

namespace fslab::ui {

// "objects": the CSV `id,X,Z,angle_deg,major,minor,height,points,volume` (no frame column);
// "cloud": the labelled cloud, binary PLY, x y z, label (object id, 0 background, -1
// dropped), u v.
void exportObjects(const ExportSpec<ObjectsExportSource>& spec, const ObjectsComputation& c,
                   const std::filesystem::path& path);
void exportObjects(const std::string& id, const ObjectsComputation& c, const std::filesystem::path& path);

}  // namespace fslab::ui

// The GUI's objects exports: the files `fslab-cli objects` writes for one pair or mixed
// frame (--out, --points-out), through the same core functions
// (core/objects/objects_output.h), so they are byte-identical for the same inputs and
// parameters. Each write is atomic; errors are InputError naming the path.
#pragma once

#include <filesystem>

#include "ui/objects/objects_controller.h"

namespace fslab::ui {

// The objects CSV `id,X,Z,angle_deg,major,minor,height,points` (no frame column).
void exportObjectsCsv(const ObjectsComputation& c, const std::filesystem::path& path);
// The labelled cloud: binary PLY, x y z, label (object id, 0 background, -1 dropped), u v.
void exportLabelledCloudPly(const ObjectsComputation& c, const std::filesystem::path& path);

}  // namespace fslab::ui

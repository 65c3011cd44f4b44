// Core data turned into image-view overlays: the image circle of a camera model and
// landmark markers (observed pixels, and pixels predicted from the rig's poses).
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <QColor>
#include <QPolygonF>

#include "core/camera/camera_model.h"
#include "core/io/floor_params.h"
#include "core/io/landmarks.h"
#include "core/io/rig.h"
#include "ui/views/image_view.h"

namespace fslab::ui {

// The edge of the field of view: the pixels of the rays with theta = model.maxTheta(),
// at `samples` azimuths phi in [0, 2 pi). It goes through the model's own project(), so it
// is right for every model (an ellipse for fx != fy, not a circle for OCam's affine
// part). Azimuths whose ray does not project are skipped.
QPolygonF imageCircle(const CameraModel& model, int samples = 360);

// One marker per observed landmark, labelled with its id.
std::vector<ImageMarker> observationMarkers(
    const std::map<std::string, Eigen::Vector2d>& observed, const QColor& color);

// One marker per landmark that projects into `camera` at its pose (none if the camera
// has no pose), labelled with the landmark's id.
std::vector<ImageMarker> predictionMarkers(const RigCamera& camera, const Landmarks& landmarks,
                                           const QColor& color);

// The target area's outline in `camera`'s image: each edge sampled every `step` metres
// (fisheye lines curve), through the camera's pose and model. Where points do not
// project (behind the camera, outside max theta) the outline is split into pieces.
std::vector<QPolygonF> targetAreaOutline(const RigCamera& camera, const TargetArea& area,
                                         double step = 0.01);

// The four corners of the area on Y = 0, in order around it:
// centre -+ width/2 across, -+ length/2 along (sin θf, 0, cos θf).
std::vector<Eigen::Vector3d> targetAreaCorners(const TargetArea& area);

}  // namespace fslab::ui

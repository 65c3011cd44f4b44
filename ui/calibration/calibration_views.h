// What the calibration page shows of each view: the table (one row per view: corners
// found in each camera, rms of each camera's corners after the solve, and the status —
// board not found and why, used, or dropped as an outlier) and the image overlays (the
// view's corners, every view's board outline for the coverage of the image circle, and
// the residuals after the solve, drawn kResidualScale times longer; the projection
// uncertainty over the image).
#pragma once

#include <vector>

#include <QPolygonF>
#include <QTableWidget>

#include "core/calib/calibrate.h"
#include "core/calib/detect.h"
#include "ui/calibration/calibration_jobs.h"
#include "ui/views/image_view.h"

namespace fslab::ui {

class CalibrationViewTable : public QTableWidget {
  Q_OBJECT

 public:
  enum Column { kView, kLeftCorners, kRightCorners, kLeftRms, kRightRms, kStatus, kColumns };

  explicit CalibrationViewTable(QWidget* parent = nullptr);
  // One row per view; rms columns empty until setResult().
  void setDetection(const CalibrationDetection& detection);
  // Fills the rms columns and flags dropped views (red, "dropped: outlier") and stereo
  // outlier pairs (amber, "stereo outlier: ...", their rms tied by the stereo relation).
  void setResult(const CalibResult& result);
  int selectedView() const;  // -1 when none
};

constexpr double kResidualScale = 10.0;

// The corners of `camera` in view `view` as crosses, the first labelled "0" (the board's
// origin, so that the grid's numbering can be checked between the cameras).
std::vector<ImageMarker> cornerMarkers(const CalibData& data, int view, int camera);
// Each view's detected board as its corners' convex hull: together they show which part
// of the image circle the calibration has seen.
std::vector<ImageOutline> coverageOutlines(const CalibData& data, int camera);
// From each observed corner along kResidualScale x (projected - observed).
std::vector<ImageOutline> residualOutlines(const CalibData& data, const CalibResult& result,
                                           int view, int camera);
// The detected image circle as a polygon (image coordinates).
QPolygonF circlePolygon(const ImageCircle& circle, int samples = 180);

// The projection uncertainty over the image: the camera image (grey) tinted with the sigma
// grid in the fslab colour map (colormap.h) from 0 to `sigma_max_px` (larger values are
// the top colour); pixels outside the model's field of view stay grey.
QImage uncertaintyImage(const QImage& grey, const ProjectionUncertainty& u, double sigma_max_px);
// The top of the colour scale: the largest sigma over the directions the views covered
// (theta up to the largest angle seen), so that the part beyond stands out as saturated.
double uncertaintyScalePx(const ProjectionUncertainty& u);

}  // namespace fslab::ui

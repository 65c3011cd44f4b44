// The world in 3D: the base plane Y = 0 as a grid, the rig's cameras (a small pyramid
// along each optical axis with the image's up side marked, and x/y/z axes in red,
// green, blue), landmarks as spheres with their ids, the target area rectangle, the
// measured floor heights as a surface coloured by height (ui/views/colormap.h, the heat map's
// colours) with a colour bar, the sampled points, and segmented objects as cylindroids
// (footprint ellipse extruded to the object's height) with labels.
// World frame as in the spec: right-handed, +Y up, base plane Y = 0.
//
// The public API takes the core's plain types; VTK stays in the .cpp (F3D's rule: no
// VTK type in a public header).
#pragma once

#include <memory>
#include <optional>

#include <utility>

#include <Eigen/Core>
#include <QImage>
#include <QMetaType>
#include <QPointF>
#include <QWidget>

#include "core/floor/heights.h"
#include "core/io/floor_params.h"
#include "core/objects/object_model.h"
#include "core/io/landmarks.h"
#include "core/io/rig.h"

namespace fslab::ui {

class SceneView3D : public QWidget {
  Q_OBJECT

 public:
  explicit SceneView3D(QWidget* parent = nullptr);
  ~SceneView3D() override;

  // Setters keep the user's view; call resetCamera() to frame new content.
  // Cameras without a pose are not drawn.
  void setRig(const Rig& rig);
  void setLandmarks(const Landmarks& landmarks);
  void setTargetArea(const std::optional<TargetArea>& area);
  // The world-grid heights as a surface through the occupied cells' means (vertical
  // exaggeration `exaggeration`: 1 = true scale), the valid samples as points at their
  // measured heights, and a colour bar in mm. Empty grid and samples: nothing drawn.
  void setFloorHeights(const HeightGrid& grid, const std::vector<FloorSample>& samples);
  void clearFloorHeights();
  void setHeightExaggeration(double exaggeration);
  double heightExaggeration() const;
  // Objects of Yamaguchi's chapter (cylindroids standing on Y = 0), labelled "#id 1.52 m".
  void setObjects(const std::vector<ObjectModel>& objects, int selected_id = 0);

  // The 3D ruler: a line between two world points with its length and height difference.
  void setRuler(const std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& ends);
  // The world point under a widget pixel: the heights surface, an object or the base
  // plane (heights at true scale, whatever the exaggeration); nullopt over the sky.
  std::optional<Eigen::Vector3d> pickAt(const QPoint& widget_pos);
  // Where a world point is drawn, in widget pixels (nullopt behind the camera).
  std::optional<QPointF> widgetFromWorld(const Eigen::Vector3d& point);

  // What is drawn (for tests): surface quads, sample points, object cylindroids.
  int shownSurfaceCells() const;
  int shownSamplePoints() const;
  int shownObjects() const;
  // The colour bar's range in m, or nullopt when no heights are shown.
  std::optional<std::pair<double, double>> heightRange() const;

  int shownCameraCount() const;
  int shownLandmarkCount() const;

  // The OpenGL widget that draws the scene (for compositing it into screenshots).
  QWidget* renderWidget() const;
  // Renders and returns the 3D picture at the widget's size.
  QImage grabFramebuffer();
  QSize sizeHint() const override { return {480, 480}; }

 public slots:
  // Looks at everything from behind and above the rig.
  void resetCamera();

 signals:
  // Ctrl+click on the scene: the world point picked (see pickAt).
  void pointPicked(const Eigen::Vector3d& point);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fslab::ui

Q_DECLARE_METATYPE(Eigen::Vector3d)

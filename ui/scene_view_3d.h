// The world in 3D: the base plane Y = 0 as a grid, the rig's cameras (a small pyramid
// along each optical axis with the image's up side marked, and x/y/z axes in red,
// green, blue), landmarks as spheres with their ids, the target area rectangle, the
// measured floor heights as a surface coloured by height (ui/colormap.h, the heat map's
// colours) with a colour bar, the sampled points, and segmented objects as cylindroids
// (footprint ellipse extruded to the object's height) with labels.
// World frame as in the spec: right-handed, +Y up, base plane Y = 0.
//
// The public API takes the core's plain types; VTK stays in the .cpp (F3D's rule: no
// VTK type in a public header).
#pragma once

#include <memory>
#include <optional>

#include <Eigen/Core>
#include <QImage>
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
  // Objects of seed 001 (cylindroids standing on Y = 0), labelled "#id 1.52 m".
  void setObjects(const std::vector<ObjectModel>& objects, int selected_id = 0);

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

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fslab::ui

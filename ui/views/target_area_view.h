// A top view of the floor (Y = 0) seen from above: world +X to the right, world -Z up
// (forward from a rig that looks along -Z, so the picture is not mirrored). It draws the
// target area rectangle, its length axis, the cameras' positions and a 0.5 m grid.
//
// Mouse: drag inside the rectangle to move it; drag one of its four corner handles to
// resize it with the opposite corner fixed (the direction stays); drag the round handle
// beyond the end of the length axis to rotate it about its centre. Every drag step emits
// targetAreaChanged(). The scale is fixed while dragging; fitView() frames the content.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <QPointF>
#include <QWidget>

#include "core/io/floor_params.h"
#include "core/io/rig.h"
#include "ui/views/top_view_mapping.h"

namespace fslab::ui {

class TargetAreaView : public QWidget {
  Q_OBJECT

 public:
  explicit TargetAreaView(QWidget* parent = nullptr);

  void setRig(const Rig& rig);
  // Shows `area` without emitting targetAreaChanged().
  void setTargetArea(const std::optional<TargetArea>& area);
  const std::optional<TargetArea>& targetArea() const { return area_; }

  // Floor (X, Z) <-> widget pixels.
  QPointF widgetFromFloor(double x, double z) const;
  Eigen::Vector2d floorFromWidget(const QPointF& p) const;  // (X, Z)
  // The area's corners in widget pixels (targetAreaCorners() order).
  std::vector<QPointF> cornerHandles() const;
  // The rotation handle, beyond the +length/2 end of the length axis.
  QPointF rotationHandle() const;

  QSize sizeHint() const override { return {320, 320}; }
  QSize minimumSizeHint() const override { return {160, 160}; }

 public slots:
  void fitView();

 signals:
  void targetAreaChanged(const fslab::TargetArea& area);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  enum class Drag { kNone, kMove, kCorner, kRotate };
  bool insideArea(const Eigen::Vector2d& xz) const;

  std::optional<TargetArea> area_;
  std::vector<Eigen::Vector2d> cameras_;  // (X, Z)
  TopViewMapping mapping_;
  bool fitted_ = false;

  Drag drag_ = Drag::kNone;
  Eigen::Vector2d drag_start_xz_, area_start_xz_, fixed_corner_xz_;
};

}  // namespace fslab::ui

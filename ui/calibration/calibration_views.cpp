#include "ui/calibration/calibration_views.h"

#include <cmath>
#include <numbers>

#include <QHeaderView>
#include <opencv2/imgproc.hpp>

#include "ui/views/colormap.h"

namespace fslab::ui {
namespace {

QTableWidgetItem* readOnlyItem(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(item->flags() & ~Qt::ItemIsEditable);
  return item;
}

const BoardObservation* observation(const CalibData& data, int view, int camera) {
  if (view < 0 || view >= int(data.views.size()) || camera >= data.num_cameras) return nullptr;
  const auto& o = data.views[view].cameras[camera];
  return o.empty() ? nullptr : &o;
}

}  // namespace

CalibrationViewTable::CalibrationViewTable(QWidget* parent) : QTableWidget(0, kColumns, parent) {
  setHorizontalHeaderLabels({tr("view"), tr("left corners"), tr("right corners"), tr("left rms px"),
                             tr("right rms px"), tr("status")});
  setSelectionBehavior(QAbstractItemView::SelectRows);
  setSelectionMode(QAbstractItemView::SingleSelection);
  verticalHeader()->setVisible(false);
  horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  horizontalHeader()->setStretchLastSection(true);
}

void CalibrationViewTable::setDetection(const CalibrationDetection& d) {
  clearContents();
  setRowCount(int(d.data.views.size()));
  for (int i = 0; i < rowCount(); ++i) {
    setItem(i, kView, readOnlyItem(QString::fromStdString(d.data.views[i].name)));
    QStringList missing;
    for (int c = 0; c < 2; ++c) {
      const bool have = c < d.data.num_cameras && i < int(d.report.cameras[c].size());
      const ImageReport* im = have ? &d.report.cameras[c][i] : nullptr;
      setItem(i, c ? kRightCorners : kLeftCorners, readOnlyItem(im ? QString::number(im->corners) : QString()));
      if (im && !im->found) {
        missing << (c ? tr("right: %1") : tr("left: %1")).arg(QString::fromStdString(im->reason));
      }
    }
    setItem(i, kLeftRms, readOnlyItem(QString()));
    setItem(i, kRightRms, readOnlyItem(QString()));
    auto* status = readOnlyItem(missing.isEmpty() ? tr("found") : tr("no board: ") + missing.join(QStringLiteral("; ")));
    if (!missing.isEmpty()) status->setForeground(QColor(160, 90, 0));
    setItem(i, kStatus, status);
  }
}

void CalibrationViewTable::setResult(const CalibResult& result) {
  for (const ViewResidual& v : result.views) {
    const auto hits = findItems(QString::fromStdString(v.view), Qt::MatchExactly);
    for (QTableWidgetItem* hit : hits) {
      if (hit->column() != kView) continue;
      const int row = hit->row();
      item(row, v.camera ? kRightRms : kLeftRms)->setText(QString::number(v.rms_px, 'f', 3));
      if (v.dropped) {
        item(row, kStatus)->setText(tr("dropped: outlier (rms %1 px)").arg(v.rms_px, 0, 'f', 2));
        for (int c = 0; c < kColumns; ++c) item(row, c)->setBackground(QColor(255, 205, 205));
      } else if (v.stereo_outlier) {
        // Both cameras' entries carry the flag; the text names both rms once the second comes.
        QString text = item(row, kStatus)->text();
        const QString part = tr("%1 %2 px tied, %3 px alone")
                                 .arg(v.camera ? tr("right") : tr("left"))
                                 .arg(v.tied_rms_px, 0, 'f', 2)
                                 .arg(v.single_rms_px, 0, 'f', 2);
        text = text.startsWith(tr("stereo outlier")) ? text + QStringLiteral("; ") + part
                                                      : tr("stereo outlier, not used for R, T: ") + part;
        item(row, kStatus)->setText(text);
        item(row, kStatus)->setToolTip(tr("The pair fits the stereo relation far worse than each camera fits it "
                                          "alone: the cameras were not exposed at the same instant while the board "
                                          "moved. Its views are used as single-camera views."));
        for (int c = 0; c < kColumns; ++c) item(row, c)->setBackground(QColor(255, 228, 170));
      } else if (item(row, kStatus)->text() == tr("found")) {
        item(row, kStatus)->setText(tr("used"));
      }
    }
  }
}

int CalibrationViewTable::selectedView() const {
  const auto rows = selectionModel() ? selectionModel()->selectedRows() : QModelIndexList{};
  return rows.isEmpty() ? -1 : rows.front().row();
}

std::vector<ImageMarker> cornerMarkers(const CalibData& data, int view, int camera) {
  std::vector<ImageMarker> markers;
  const BoardObservation* o = observation(data, view, camera);
  if (!o) return markers;
  for (size_t k = 0; k < o->pixels.size(); ++k) {
    markers.push_back({QPointF(o->pixels[k].x(), o->pixels[k].y()), k == 0 ? QStringLiteral("0") : QString(),
                       k == 0 ? QColor(255, 80, 80) : QColor(255, 230, 0), ImageMarker::Shape::kCross});
  }
  return markers;
}

std::vector<ImageOutline> coverageOutlines(const CalibData& data, int camera) {
  std::vector<ImageOutline> outlines;
  for (int i = 0; i < int(data.views.size()); ++i) {
    const BoardObservation* o = observation(data, i, camera);
    if (!o || o->pixels.size() < 3) continue;
    std::vector<cv::Point2f> points, hull;
    for (const auto& p : o->pixels) points.emplace_back(float(p.x()), float(p.y()));
    cv::convexHull(points, hull);
    ImageOutline outline;
    for (const auto& p : hull) outline.points << QPointF(p.x, p.y);
    outline.color = QColor(80, 255, 120, 150);
    outline.closed = true;
    outlines.push_back(outline);
  }
  return outlines;
}

std::vector<ImageOutline> residualOutlines(const CalibData& data, const CalibResult& result,
                                           int view, int camera) {
  std::vector<ImageOutline> outlines;
  const BoardObservation* o = observation(data, view, camera);
  if (!o) return outlines;
  for (const ViewResidual& v : result.views) {
    if (v.view != data.views[view].name || v.camera != camera || v.residuals.size() != o->pixels.size()) continue;
    for (size_t k = 0; k < v.residuals.size(); ++k) {
      if (!v.residuals[k].allFinite()) continue;
      const Eigen::Vector2d a = o->pixels[k], b = a + kResidualScale * v.residuals[k];
      ImageOutline line;
      line.points << QPointF(a.x(), a.y()) << QPointF(b.x(), b.y());
      line.color = v.dropped ? QColor(255, 60, 60) : QColor(255, 0, 255);
      outlines.push_back(line);
    }
  }
  return outlines;
}

QImage uncertaintyImage(const QImage& grey, const ProjectionUncertainty& u, double sigma_max_px) {
  QImage out = grey.convertToFormat(QImage::Format_RGB32);
  if (u.step_px <= 0 || u.grid.empty()) return out;
  for (int y = 0; y < out.height(); ++y) {
    auto* line = reinterpret_cast<QRgb*>(out.scanLine(y));
    const int i = std::min(u.rows - 1, y / u.step_px);
    for (int x = 0; x < out.width(); ++x) {
      const int j = std::min(u.cols - 1, x / u.step_px);
      const float sigma = u.grid[size_t(i) * u.cols + j];
      if (!std::isfinite(sigma)) continue;
      const QColor c = colorFor(sigma / sigma_max_px);
      const int g = qGray(line[x]);
      // 70 % colour, 30 % image: the scene stays recognisable under the map.
      line[x] = qRgb((7 * c.red() + 3 * g) / 10, (7 * c.green() + 3 * g) / 10, (7 * c.blue() + 3 * g) / 10);
    }
  }
  return out;
}

double uncertaintyScalePx(const ProjectionUncertainty& u) {
  double hi = 0.0;
  for (const auto& a : u.at_angles) {
    if (a.theta_deg <= u.max_theta_seen_deg + 1e-9) hi = std::max(hi, a.sigma_px);
  }
  return hi > 0.0 ? hi : 1.0;
}

QPolygonF circlePolygon(const ImageCircle& circle, int samples) {
  QPolygonF polygon;
  for (int i = 0; i < samples; ++i) {
    const double phi = 2.0 * std::numbers::pi * i / samples;
    polygon << QPointF(circle.centre.x() + circle.radius * std::cos(phi),
                       circle.centre.y() + circle.radius * std::sin(phi));
  }
  return polygon;
}

}  // namespace fslab::ui

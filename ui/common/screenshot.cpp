#include "ui/common/screenshot.h"

#include <algorithm>

#include <QOpenGLWidget>
#include <QPainter>
#include <QWidget>

#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab::ui {

QImage grabWithGl(QWidget* top) {
  QImage shot = top->grab().toImage().convertToFormat(QImage::Format_RGB32);
  // grab() renders at the device pixel ratio; composite in logical coordinates.
  shot.setDevicePixelRatio(1.0);
  const double ratio = double(shot.width()) / std::max(1, top->width());
  QPainter painter(&shot);
  for (QOpenGLWidget* gl : top->findChildren<QOpenGLWidget*>()) {
    if (!gl->isVisible() || gl->width() == 0 || gl->height() == 0) continue;
    const QImage frame = gl->grabFramebuffer();
    if (frame.isNull()) continue;
    const QPoint at = gl->mapTo(top, QPoint(0, 0));
    const QRectF target(at.x() * ratio, at.y() * ratio, gl->width() * ratio, gl->height() * ratio);
    painter.drawImage(target, frame);
  }
  painter.end();
  return shot;
}

void saveImageAtomic(const QImage& image, const std::filesystem::path& path) {
  if (image.isNull()) throw InputError(path.string() + ": nothing to save (empty image)");
  writeFileAtomic(path, [&](const std::filesystem::path& tmp) {
    if (!image.save(QString::fromStdString(tmp.string()), "PNG")) {
      throw InputError(path.string() + ": cannot write the PNG");
    }
  });
}

}  // namespace fslab::ui

#include "ui/common/app_setup.h"

#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>

namespace fslab::ui {

void prepareApplication() {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
}

}  // namespace fslab::ui

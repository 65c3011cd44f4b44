// Screenshots of whole windows. QWidget::grab() does not capture what OpenGL widgets
// (the VTK 3D view) draw, so their framebuffers are grabbed separately and painted over
// the grab at their place.
#pragma once

#include <filesystem>

#include <QImage>

class QWidget;

namespace fslab::ui {

// `top` and all its visible children, OpenGL content included, at logical size.
QImage grabWithGl(QWidget* top);

// Writes a PNG atomically (temporary file, then rename). Throws InputError naming the
// path when it cannot be written.
void saveImageAtomic(const QImage& image, const std::filesystem::path& path);

}  // namespace fslab::ui

// Screenshots of whole windows, OpenGL content (the VTK 3D view) included. Qt 5.15's
// QWidget::grab() already draws QOpenGLWidget children from their framebuffers (measured
// here: the same PNG with and without the step below), but that is not promised for every
// platform and widget setup (native child windows, other Qt versions), so each visible
// QOpenGLWidget's grabFramebuffer() is painted over its place as well.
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

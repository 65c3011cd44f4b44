// What a process must do before it creates its QApplication so that fslab's widgets work:
// the entry point (app/gui) and the GUI tests call the same function, so neither needs to
// know that the 3D view is VTK.
#pragma once

namespace fslab::ui {

// Sets the default OpenGL surface format the 3D view needs (VTK's QVTKOpenGLNativeWidget
// requires it to be set before the QApplication exists) and turns on Qt 5's high-DPI
// scaling (Qt::AA_EnableHighDpiScaling, Qt::AA_UseHighDpiPixmaps: on a 4K or 200 % screen
// the window is laid out in device-independent pixels and icons are drawn sharp; Qt 6 does
// both always). Both attributes must be set before the QApplication is made.
void prepareApplication();

}  // namespace fslab::ui

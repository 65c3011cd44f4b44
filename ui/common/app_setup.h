// What a process must do before it creates its QApplication so that fslab's widgets work:
// the entry point (app/gui) and the GUI tests call the same function, so neither needs to
// know that the 3D view is VTK.
#pragma once

namespace fslab::ui {

// Sets the default OpenGL surface format the 3D view needs (VTK's QVTKOpenGLNativeWidget
// requires it to be set before the QApplication exists).
void prepareApplication();

}  // namespace fslab::ui

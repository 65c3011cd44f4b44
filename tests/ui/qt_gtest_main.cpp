// main() of the GUI tests: GoogleTest inside a QApplication, prepared as the application
// prepares it. Settings go to a private directory so that tests never read or change the
// user's saved window layout.
#include <QApplication>
#include <QTemporaryDir>
#include <gtest/gtest.h>

#include "ui/app_setup.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  QTemporaryDir config;
  qputenv("XDG_CONFIG_HOME", config.path().toLocal8Bit());
  fslab::ui::prepareApplication();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("fslab-tests");
  QApplication::setApplicationName("fslab-tests");
  return RUN_ALL_TESTS();
}

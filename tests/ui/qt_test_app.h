// The QApplication of the GUI tests, prepared as the application prepares it, with
// settings in a private directory so that tests never read or change the user's saved
// window layout; runs every registered test. qt_gtest_main.cpp's main() and the peer
// test's own main() (which first enters a network namespace) both end here.
#pragma once

#include <QApplication>
#include <QTemporaryDir>
#include <gtest/gtest.h>

#include "ui/common/app_setup.h"

namespace fslab::testing {

inline int runTestsInApplication(int& argc, char** argv) {
  QTemporaryDir config;
  qputenv("XDG_CONFIG_HOME", config.path().toLocal8Bit());
  fslab::ui::prepareApplication();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("fslab-tests");
  QApplication::setApplicationName("fslab-tests");
  return RUN_ALL_TESTS();
}

}  // namespace fslab::testing

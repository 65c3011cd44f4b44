// main() of the GUI tests: GoogleTest inside the tests' QApplication (qt_test_app.h).
#include <gtest/gtest.h>

#include "tests/ui/qt_test_app.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return fslab::testing::runTestsInApplication(argc, argv);
}

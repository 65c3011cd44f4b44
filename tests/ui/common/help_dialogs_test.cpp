// The Help menu's windows (ui/common/help_dialogs.h) and the application's preparation
// (ui/common/app_setup.h): About says what `fslab --version` says (version, licence as in
// LICENSE), the two papers by what they are and the Qt, VTK and OpenCV in use; the user
// guide is found where the .deb installs it or in the source tree, shown with its images,
// and a guide that is nowhere is a warning naming where it was looked for; the shortcuts
// list every menu entry with a shortcut; high-DPI scaling is on. The About window is
// saved to test-output/ui/about.png to be looked at.
#include "ui/common/help_dialogs.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <QAction>
#include <QApplication>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QRegularExpression>
#include <QStatusBar>
#include <QTextBrowser>
#include <QTest>
#include <gtest/gtest.h>
#include <opencv2/core/version.hpp>

#include "core/io/report.h"
#include "tests/ui/gui_window.h"
#include "ui/common/message_log.h"

namespace fslab::ui {
namespace {

namespace fs = std::filesystem;

fs::path outputDir() {
  const fs::path out = fs::path(FSLAB_BINARY_DIR) / "test-output" / "ui";
  fs::create_directories(out);
  return out;
}

// The tests' QApplication is prepared as the application's (qt_test_app.h).
TEST(AppSetup, HighDpiScalingIsOnBeforeTheApplicationExists) {
  EXPECT_TRUE(QCoreApplication::testAttribute(Qt::AA_EnableHighDpiScaling));
  EXPECT_TRUE(QCoreApplication::testAttribute(Qt::AA_UseHighDpiPixmaps));
}

TEST(HelpDialogs, AboutSaysVersionLicencePapersAndLibraries) {
  const QString html = aboutHtml();
  const QString plain = [&]() {
    QTextDocument d;
    d.setHtml(html);
    return d.toPlainText();
  }();
  // What `fslab --version` prints: "fslab 0.1.0" and "Licence: Apache-2.0 (...)".
  const std::string version = versionText("fslab");
  const QString first = QString::fromStdString(version.substr(0, version.find('\n')));
  EXPECT_TRUE(plain.contains(first)) << plain.toStdString();
  EXPECT_TRUE(plain.contains(QString("Licence: %1").arg(softwareLicense()))) << plain.toStdString();
  // The licence the repository's LICENSE holds.
  std::ifstream in(fs::path(FSLAB_TEST_DATA_DIR).parent_path().parent_path() / "LICENSE");
  std::stringstream licence;
  licence << in.rdbuf();
  ASSERT_NE(licence.str().find("Apache License"), std::string::npos);
  ASSERT_NE(licence.str().find("Version 2.0"), std::string::npos);
  EXPECT_STREQ(softwareLicense(), "Apache-2.0");
  // The papers by what they are, never by a seed number.
  EXPECT_TRUE(plain.contains("the floor-plane rectification paper"));
  EXPECT_TRUE(plain.contains("Yamaguchi, “Three Dimensional Measurement Using Fisheye Stereo Vision”"));
  EXPECT_FALSE(plain.contains("seed"));
  // The libraries in use.
  EXPECT_TRUE(plain.contains(QString("Qt %1 (running on %2)").arg(QT_VERSION_STR, qVersion()))) << plain.toStdString();
  EXPECT_TRUE(plain.contains(QString("OpenCV %1").arg(CV_VERSION)));
  EXPECT_TRUE(plain.contains(QRegularExpression("VTK 9\\.\\d+\\.\\d+")));

  QWidget parent;
  HelpDialog* d = showAboutDialog(&parent);
  ASSERT_TRUE(QTest::qWaitForWindowExposed(d));
  EXPECT_EQ(d->windowTitle(), "About fslab");
  EXPECT_EQ(d->browser()->toPlainText(), plain);
  d->grab().save(QString::fromStdString((outputDir() / "about.png").string()));
  d->close();
}

TEST(HelpDialogs, TheUserGuideIsFoundShownOrNamedMissing) {
  const QStringList c = userGuideCandidates();
  ASSERT_EQ(c.size(), 2);
  // Installed as cmake/Packaging.cmake puts docs/ into the .deb (docs/packaging.md).
  EXPECT_TRUE(c[0].endsWith("/share/doc/fslab/docs/user-guide.md")) << c[0].toStdString();
  const QString source = QString::fromStdString((fs::path(FSLAB_TEST_DATA_DIR).parent_path().parent_path() /
                                                  "docs" / "user-guide.md").lexically_normal().string());
  EXPECT_EQ(c[1], source);
  // From a build folder nothing is installed beside the program: the source tree's.
  EXPECT_EQ(findUserGuide(c), source);
  EXPECT_EQ(findUserGuide({"/nonexistent/user-guide.md", source}), source);
  EXPECT_EQ(findUserGuide({"/nonexistent/user-guide.md"}), "");
  EXPECT_EQ(findUserGuide({QString::fromStdString(fs::path(FSLAB_TEST_DATA_DIR).string())}), "");  // a folder

  QMainWindow window;
  MessageLog log(window.statusBar(), &window);
  HelpDialog* d = showUserGuide(&window, c, &log, nullptr);
  ASSERT_NE(d, nullptr);
  const QString text = d->browser()->toPlainText();
  EXPECT_TRUE(text.startsWith("fslab user guide")) << text.left(80).toStdString();
  // Markdown rendered, not shown as source.
  EXPECT_FALSE(text.contains("## 1. Open a source"));
  EXPECT_TRUE(text.contains("1. Open a source"));
  // The guide's images load from beside it.
  const QVariant image = d->browser()->loadResource(QTextDocument::ImageResource, QUrl("images/guide-calibration.png"));
  EXPECT_TRUE(image.isValid());
  d->close();
  EXPECT_TRUE(log.entries().empty());

  EXPECT_EQ(showUserGuide(&window, {"/nonexistent/a/user-guide.md", "/nonexistent/b/user-guide.md"}, &log, nullptr),
            nullptr);
  ASSERT_EQ(log.entries().size(), 1u);
  EXPECT_EQ(log.entries()[0].level, LogEntry::Level::kWarning);
  EXPECT_EQ(log.entries()[0].text, "User guide: docs/user-guide.md not found; looked in /nonexistent/a/user-guide.md, "
                                   "/nonexistent/b/user-guide.md");
}

TEST(HelpDialogs, ShortcutsListEveryMenuEntryWithOne) {
  auto w = testing::newWindow();
  int with_shortcut = 0;
  std::function<void(const QMenu*)> count = [&](const QMenu* m) {
    for (const QAction* a : m->actions()) {
      if (a->menu()) count(a->menu());
      else if (!a->isSeparator() && !a->shortcut().isEmpty()) ++with_shortcut;
    }
  };
  for (const QAction* top : w->menuBar()->actions()) count(top->menu());
  const QString html = shortcutsHtml(w->menuBar());
  EXPECT_GE(with_shortcut, 15);
  EXPECT_EQ(html.count("<tr>"), with_shortcut + 4);  // and the four mouse and panel rows
  EXPECT_TRUE(html.contains("File → Save session</td><td><b>Ctrl+S</b>")) << html.toStdString();
  EXPECT_TRUE(html.contains("Help → User guide</td><td><b>F1</b>"));
  EXPECT_TRUE(html.contains("View → Messages</td><td><b>Ctrl+M</b>"));
  HelpDialog* d = w->showShortcuts();
  EXPECT_EQ(d->windowTitle(), "Keyboard shortcuts");
  d->close();
  // Help → About and User guide open their windows.
  HelpDialog* about = w->showAbout();
  EXPECT_EQ(about->objectName(), "aboutDialog");
  about->close();
  HelpDialog* guide = w->showUserGuide();
  ASSERT_NE(guide, nullptr);
  guide->close();
}

}  // namespace
}  // namespace fslab::ui

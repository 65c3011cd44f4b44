// The window's menus, docks and toolbars as a user meets them, against a stored listing
// (tests/data/ui/menus.txt): every entry in order with its shortcut, tooltip, status tip,
// checkable and enabled state, and every dock with its title and area. A menu entry that
// moves, disappears or loses its shortcut shows up as a difference; the actual listing is
// saved to test-output/ui/menus-actual.txt. After an intended change, run with
// FSLAB_UPDATE_BASELINES=1 to store the new listing (then read the diff before commit).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QHelpEvent>
#include <QMenu>
#include <QMenuBar>
#include <QSignalSpy>
#include <QToolBar>
#include <QToolTip>
#include <gtest/gtest.h>

#include "tests/ui/gui_window.h"

namespace fslab::ui {
namespace {

namespace fs = std::filesystem;
using testing::demoWindow;
using testing::newWindow;

void listMenu(const QMenu* menu, const QString& indent, std::ostringstream& out) {
  for (const QAction* a : menu->actions()) {
    if (a->isSeparator()) {
      out << indent.toStdString() << "----\n";
      continue;
    }
    out << indent.toStdString() << a->text().toStdString();
    if (!a->shortcut().isEmpty()) out << " | shortcut " << a->shortcut().toString().toStdString();
    if (a->toolTip() != QString(a->text()).remove('&')) out << " | tooltip " << a->toolTip().toStdString();
    if (!a->statusTip().isEmpty()) out << " | status " << a->statusTip().toStdString();
    if (a->isCheckable()) out << (a->isChecked() ? " | checked" : " | unchecked");
    if (!a->isEnabled()) out << " | disabled";
    out << "\n";
    if (a->menu()) listMenu(a->menu(), indent + "    ", out);
  }
}

std::string listing(QMainWindow* w) {
  std::ostringstream out;
  for (const QAction* top : w->menuBar()->actions()) {
    out << "menu " << top->text().toStdString() << "\n";
    listMenu(top->menu(), "    ", out);
  }
  for (const QDockWidget* dock : w->findChildren<QDockWidget*>()) {
    out << "dock " << dock->objectName().toStdString() << " | " << dock->windowTitle().toStdString() << " | area "
        << int(w->dockWidgetArea(const_cast<QDockWidget*>(dock))) << "\n";
  }
  for (const QToolBar* bar : w->findChildren<QToolBar*>()) {
    out << "toolbar " << bar->objectName().toStdString() << " | " << bar->windowTitle().toStdString() << "\n";
  }
  return out.str();
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void expectMatchesBaseline(const std::string& name, const std::string& actual) {
  const fs::path baseline = fs::path(FSLAB_TEST_DATA_DIR) / "ui" / (name + ".txt");
  if (std::getenv("FSLAB_UPDATE_BASELINES")) {
    std::ofstream(baseline) << actual;
    return;
  }
  const fs::path out = fs::path(FSLAB_BINARY_DIR) / "test-output" / "ui";
  fs::create_directories(out);
  std::ofstream(out / (name + "-actual.txt")) << actual;
  EXPECT_EQ(actual, readFile(baseline)) << "actual listing: " << (out / (name + "-actual.txt")).string();
}

TEST(MenusTest, ANewWindowHasItsMenusDocksAndToolbars) {
  auto w = newWindow();
  expectMatchesBaseline("menus", listing(w.get()));
}

// A scene shown changes no entry (the exports stay enabled and say why when empty).
TEST(MenusTest, TheDemoSceneChangesNoEntry) {
  auto w = demoWindow();
  expectMatchesBaseline("menus", listing(w.get()));
}

// Qt menus keep their entries' tooltips to themselves unless told: every menu shows them,
// and hovering an entry with one (View → Exaggerate heights) shows its text.
TEST(MenusTest, EveryMenuShowsItsEntriesTooltips) {
  auto w = newWindow();
  // Every menu a user can open: the menu bar's and their submenus.
  std::vector<const QMenu*> menus;
  std::function<void(const QMenu*)> walk = [&](const QMenu* m) {
    menus.push_back(m);
    for (const QAction* a : m->actions())
      if (a->menu()) walk(a->menu());
  };
  for (const QAction* top : w->menuBar()->actions()) walk(top->menu());
  EXPECT_EQ(menus.size(), 8u);  // File (Open recent, Save screenshot of a view), Pose, Objects, Tools, View, Help
  for (const QMenu* m : menus) EXPECT_TRUE(m->toolTipsVisible()) << m->title().toStdString();

  QMenu* view = nullptr;
  for (QAction* top : w->menuBar()->actions())
    if (top->text() == "&View") view = top->menu();
  ASSERT_NE(view, nullptr);
  QAction* exaggerate = nullptr;
  for (QAction* a : view->actions())
    if (a->text().startsWith("E&xaggerate")) exaggerate = a;
  ASSERT_NE(exaggerate, nullptr);
  view->popup(w->mapToGlobal(QPoint(200, 40)));
  ASSERT_TRUE(QTest::qWaitFor([view]() { return view->isVisible(); }, 5000));
  const QPoint at = view->actionGeometry(exaggerate).center();
  QHelpEvent hover(QEvent::ToolTip, at, view->mapToGlobal(at));
  QApplication::sendEvent(view, &hover);
  EXPECT_EQ(QToolTip::text(), "Centimetre steps on a metre-wide floor are hard to see at true scale");
  QToolTip::hideText();
  view->hide();
}

}  // namespace
}  // namespace fslab::ui

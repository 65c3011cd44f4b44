// The Help menu's windows: About fslab (the version and licence as `fslab --version`
// prints them, the papers the method comes from, the Qt, VTK and OpenCV in use), the user
// guide (docs/user-guide.md shown in the app, as installed or from the source tree), and
// the keyboard shortcuts (read from the menus, so the list is always the menus' own).
// Each window is modeless and deletes itself when closed.
#pragma once

#include <QDialog>
#include <QString>
#include <QStringList>

class QMenuBar;
class QTextBrowser;

namespace fslab::ui {

class MessageLog;

// The About text (HTML): name, version, licence, the papers, the libraries' versions.
QString aboutHtml();

// Where the user guide may be, in order: installed beside the program
// (<prefix>/share/doc/fslab/docs/user-guide.md, as cmake/Packaging.cmake installs the docs
// into the .deb), then the source tree the program was built from (a build folder).
QStringList userGuideCandidates();
// The first candidate that is a readable file; "" when none is.
QString findUserGuide(const QStringList& candidates);

// A window showing one text: About, the guide (Markdown, images found beside it), the
// shortcuts. browser() for tests.
class HelpDialog : public QDialog {
  Q_OBJECT

 public:
  HelpDialog(const QString& title, QWidget* parent);
  QTextBrowser* browser() const { return browser_; }

 private:
  QTextBrowser* browser_;
};

HelpDialog* showAboutDialog(QWidget* parent);
// The guide found among `candidates`; when none is there, nullptr and a warning naming
// the places looked in (through `log`, a message box when `box_parent` is not null).
HelpDialog* showUserGuide(QWidget* parent, const QStringList& candidates, MessageLog* log, QWidget* box_parent);
// Every menu entry with a shortcut ("File → Save session    Ctrl+S") and the mouse's
// and keys' uses outside the menus.
QString shortcutsHtml(const QMenuBar* menus);
HelpDialog* showShortcutsDialog(QWidget* parent, const QMenuBar* menus);

}  // namespace fslab::ui

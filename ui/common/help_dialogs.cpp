#include "ui/common/help_dialogs.h"

#include <QAction>
#include <QCoreApplication>
#include <QDialogButtonBox>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QMenu>
#include <QMenuBar>
#include <QTextBrowser>
#include <QVBoxLayout>
#include <opencv2/core/version.hpp>
#include <opencv2/core/utility.hpp>
#include <vtkVersion.h>

#include "core/io/report.h"
#include "ui/common/message_log.h"

namespace fslab::ui {
namespace {

QString esc(const QString& s) { return s.toHtmlEscaped(); }

// "File → Open recent → 1 a.json": the menu path of every action with a shortcut.
void listShortcuts(const QMenu* menu, const QString& path, QStringList& rows) {
  for (const QAction* a : menu->actions()) {
    if (a->isSeparator()) continue;
    const QString name = path + " → " + QString(a->text()).remove('&');
    if (a->menu()) {
      listShortcuts(a->menu(), name, rows);
    } else if (!a->shortcut().isEmpty()) {
      rows << QString("<tr><td>%1</td><td><b>%2</b></td></tr>")
                  .arg(esc(name), esc(a->shortcut().toString(QKeySequence::NativeText)));
    }
  }
}

}  // namespace

QString aboutHtml() {
  const QString version = QString::fromUtf8(softwareVersion());
  const QString licence = QString::fromUtf8(softwareLicense());
  return QString(
             "<h2>fslab %1</h2>"
             "<p>Fisheye stereo floor heights and 3D measurement.</p>"
             "<p><b>Licence:</b> %2 (the file LICENSE; installed as /usr/share/doc/fslab/LICENSE).</p>"
             "<p><b>The method comes from</b></p><ul>"
             "<li>the floor-plane rectification paper: the floor's height around the current foothold from a "
             "forward-looking fisheye stereo pair — the pose from landmarks, both images rectified onto the floor "
             "plane, bidirectional matching, heights from intersecting rays;</li>"
             "<li>J. Yamaguchi, “Three Dimensional Measurement Using Fisheye Stereo Vision”: projection models, "
             "background subtraction, clustering and object models.</li></ul>"
             "<p>How the code follows them: docs/algorithms.md.</p>"
             "<p><b>Built with</b> Qt %3 (running on %4), VTK %5, OpenCV %6.</p>")
      .arg(esc(version), esc(licence), QT_VERSION_STR, esc(qVersion()), esc(vtkVersion::GetVTKVersion()),
           esc(QString::fromStdString(cv::getVersionString())));
}

QStringList userGuideCandidates() {
  QStringList out;
  // Installed: the program in <prefix>/bin, the docs in <prefix>/<datadir>/doc/fslab/docs.
  out << QDir::cleanPath(QCoreApplication::applicationDirPath() + "/../" FSLAB_INSTALL_DOCS_DIR "/user-guide.md");
  out << QDir::cleanPath(FSLAB_SOURCE_DOCS_DIR "/user-guide.md");  // run from a build folder
  out.removeDuplicates();
  return out;
}

QString findUserGuide(const QStringList& candidates) {
  for (const QString& c : candidates) {
    const QFileInfo info(c);
    if (info.isFile() && info.isReadable()) return info.absoluteFilePath();
  }
  return {};
}

HelpDialog::HelpDialog(const QString& title, QWidget* parent) : QDialog(parent), browser_(new QTextBrowser) {
  setWindowTitle(title);
  setAttribute(Qt::WA_DeleteOnClose);
  browser_->setOpenExternalLinks(true);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(browser_, 1);
  layout->addWidget(buttons);
}

HelpDialog* showAboutDialog(QWidget* parent) {
  auto* d = new HelpDialog(QObject::tr("About fslab"), parent);
  d->setObjectName("aboutDialog");
  d->browser()->setHtml(aboutHtml());
  d->resize(560, 440);
  d->show();
  return d;
}

HelpDialog* showUserGuide(QWidget* parent, const QStringList& candidates, MessageLog* log, QWidget* box_parent) {
  const QString path = findUserGuide(candidates);
  QFile file(path);
  if (path.isEmpty() || !file.open(QIODevice::ReadOnly)) {
    log->warning(QObject::tr("User guide"),
                 QObject::tr("docs/user-guide.md not found; looked in %1").arg(candidates.join(", ")), box_parent);
    return nullptr;
  }
  auto* d = new HelpDialog(QObject::tr("fslab user guide"), parent);
  d->setObjectName("userGuideDialog");
  d->browser()->setSearchPaths({QFileInfo(path).absolutePath()});  // images/… beside the guide
  d->browser()->setMarkdown(QString::fromUtf8(file.readAll()));
  d->setToolTip(path);
  d->resize(900, 760);
  d->show();
  return d;
}

QString shortcutsHtml(const QMenuBar* menus) {
  QStringList rows;
  for (const QAction* top : menus->actions())
    if (top->menu()) listShortcuts(top->menu(), QString(top->text()).remove('&'), rows);
  const QStringList mouse = {
      QObject::tr("<tr><td>Heights profile: wheel / Ctrl+wheel / Shift+wheel</td><td><b>zoom both axes / the "
                  "distance / the height</b></td></tr>"),
      QObject::tr("<tr><td>Heights profile: drag, double-click</td><td><b>pan, reset the zoom</b></td></tr>"),
      QObject::tr("<tr><td>Heights: Keep for comparison</td><td><b>Ctrl+K</b></td></tr>"),
      QObject::tr("<tr><td>3D view: Ctrl+click two points</td><td><b>the ruler's ends</b></td></tr>")};
  return QObject::tr("<h3>Menus</h3><table cellspacing=4>%1</table><h3>Mouse and panels</h3><table cellspacing=4>%2"
                     "</table>")
      .arg(rows.join(""), mouse.join(""));
}

HelpDialog* showShortcutsDialog(QWidget* parent, const QMenuBar* menus) {
  auto* d = new HelpDialog(QObject::tr("Keyboard shortcuts"), parent);
  d->setObjectName("shortcutsDialog");
  d->browser()->setHtml(shortcutsHtml(menus));
  d->resize(620, 640);
  d->show();
  return d;
}

}  // namespace fslab::ui

#include "ui/capture/live_source_dialog.h"

#include <memory>
#include <mutex>
#include <optional>

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QStringList>
#include <QTimer>
#include <QVBoxLayout>

#include "core/capture/aravis_camera.h"
#include "core/capture/detached_jobs.h"
#include "core/capture/v4l2_camera.h"

namespace fslab::ui {
namespace {

std::vector<FoundCamera> listCameras() {
  std::vector<FoundCamera> out;
  for (const auto& d : listAravisCameras()) {
    out.push_back({FoundCamera::Backend::Aravis, QString::fromStdString(d.id),
                   QString::fromStdString(d.id + " (" + d.vendor + " " + d.model + ", " + d.protocol + " " +
                                          d.address + ")")});
  }
  for (const auto& d : listV4l2Devices()) {
    if (!d.capture) continue;
    QStringList formats;
    for (const auto& f : d.formats) {
      QStringList sizes;
      for (std::size_t i = 0; i < f.sizes.size() && i < 6; ++i)
        sizes << QString("%1x%2").arg(f.sizes[i].first).arg(f.sizes[i].second);
      if (f.sizes.size() > 6) sizes << "…";
      formats << QString::fromStdString(f.fourcc) + (f.supported ? "" : " (not supported)") + ": " + sizes.join(", ");
    }
    out.push_back({FoundCamera::Backend::V4l2, QString::fromStdString(d.path),
                   QString::fromStdString(d.path + " (" + d.card + ", " + d.driver + ")"), formats.join("\n")});
  }
  return out;
}

QSpinBox* intBox(int lo, int hi, const QString& special, const QString& suffix = {}) {
  auto* b = new QSpinBox;
  b->setRange(lo, hi);
  b->setSpecialValueText(special);
  b->setSuffix(suffix);
  return b;
}

QDoubleSpinBox* realBox(double lo, double hi, int decimals, const QString& special, const QString& suffix = {}) {
  auto* b = new QDoubleSpinBox;
  b->setRange(lo, hi);
  b->setDecimals(decimals);
  b->setSpecialValueText(special);
  b->setSuffix(suffix);
  return b;
}

enum Mode { kStereo = 0, kMixed = 1, kOther = 2 };

}  // namespace

QString sourceForCameras(const FoundCamera& left, const FoundCamera* right) {
  const QString kind = left.backend == FoundCamera::Backend::Aravis ? "aravis" : "v4l2";
  if (!right) return kind + "-mixed:" + left.id;
  if (right->backend != left.backend) return {};
  return kind + ":" + left.id + "," + right->id;
}

LiveSourceDialog::LiveSourceDialog(const CaptureRequest& initial, QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Open live cameras"));
  auto* layout = new QVBoxLayout(this);

  auto* cams = new QFormLayout;
  mode_ = new QComboBox;
  mode_->setObjectName("mode");
  mode_->addItems({tr("Stereo pair: two cameras"), tr("Mixed frames: one camera holding both views"),
                   tr("Other source (recording, synthetic scene, a camera not listed)")});
  cams->addRow(tr("Rig"), mode_);
  auto* left_row = new QHBoxLayout;
  left_camera_ = new QComboBox;
  left_camera_->setObjectName("leftCamera");
  left_camera_->setMinimumContentsLength(40);
  refresh_ = new QPushButton(tr("Find cameras"));
  refresh_->setObjectName("findCameras");
  refresh_->setToolTip(tr("List the Aravis (GigE / USB3 Vision) and V4L2 cameras again"));
  left_row->addWidget(left_camera_, 1);
  left_row->addWidget(refresh_);
  cams->addRow(tr("Left camera"), left_row);
  right_camera_ = new QComboBox;
  right_camera_->setObjectName("rightCamera");
  right_label_ = new QLabel(tr("Right camera"));
  cams->addRow(right_label_, right_camera_);
  source_ = new QLineEdit;
  source_->setToolTip(tr("aravis:LEFT_ID,RIGHT_ID · aravis-mixed:ID · v4l2:/dev/videoA,/dev/videoB · "
                         "v4l2-mixed:/dev/videoN · recording:DIR · synthetic:floor|road|SCENE.json"));
  cams->addRow(tr("Source"), source_);
  swap_fields_ = new QCheckBox(tr("Left camera in the odd rows (mixed frames)"));
  cams->addRow(QString(), swap_fields_);
  layout->addLayout(cams);

  auto* settings = new QFormLayout;
  const QString own = tr("camera's own");
  width_ = intBox(0, 65535, own, " px");
  height_ = intBox(0, 65535, own, " px");
  auto* size_row = new QHBoxLayout;
  size_row->addWidget(width_);
  size_row->addWidget(new QLabel("×"));
  size_row->addWidget(height_);
  settings->addRow(tr("Image or region size"), size_row);
  x_ = intBox(0, 65535, QString(), " px");
  y_ = intBox(0, 65535, QString(), " px");
  auto* offset_row = new QHBoxLayout;
  offset_row->addWidget(x_);
  offset_row->addWidget(new QLabel(","));
  offset_row->addWidget(y_);
  settings->addRow(tr("Region offset (Aravis)"), offset_row);
  fps_ = realBox(0, 1000, 2, own, " fps");
  settings->addRow(tr("Frame rate"), fps_);
  pixel_format_ = new QComboBox;
  pixel_format_->setEditable(true);
  pixel_format_->addItems({"", "Mono8", "Mono16", "BayerRG8", "BayerGR8", "BayerGB8", "BayerBG8", "GREY", "YUYV",
                           "MJPG"});
  pixel_format_->setToolTip(tr("Aravis: Mono8, Mono16, Bayer 8-bit (converted to grey); V4L2: GREY, YUYV, MJPG; "
                               "empty: the camera's own"));
  settings->addRow(tr("Pixel format"), pixel_format_);
  exposure_ = realBox(0, 1e7, 1, own, " µs");
  settings->addRow(tr("Exposure (Aravis)"), exposure_);
  gain_ = realBox(-1, 1000, 2, own);
  settings->addRow(tr("Gain (Aravis)"), gain_);
  packet_size_ = intBox(0, 65535, tr("negotiate"), " bytes");
  settings->addRow(tr("GigE packet size"), packet_size_);
  trigger_ = new QComboBox;
  trigger_->addItem(tr("free run"), "free");
  trigger_->addItem(tr("software: one trigger to both cameras per frame"), "software");
  settings->addRow(tr("Trigger"), trigger_);
  tolerance_ = realBox(0, 1000, 2, tr("half a frame period"), " ms");
  settings->addRow(tr("Pairing tolerance"), tolerance_);
  realtime_ = new QCheckBox(tr("Replay recordings at their own timing (else as fast as they are read)"));
  settings->addRow(QString(), realtime_);
  layout->addLayout(settings);

  problem_ = new QLabel;
  problem_->setWordWrap(true);
  problem_->setStyleSheet("color: #b00020");
  layout->addWidget(problem_);
  buttons_ = new QDialogButtonBox(QDialogButtonBox::Open | QDialogButtonBox::Cancel);
  layout->addWidget(buttons_);
  connect(buttons_, &QDialogButtonBox::accepted, this, [this]() {
    if (problem().isEmpty()) accept();
  });
  connect(buttons_, &QDialogButtonBox::rejected, this, &QDialog::reject);

  setRequest(initial);
  connect(mode_, qOverload<int>(&QComboBox::activated), this, [this](int) { sourceFromCameras(); });
  connect(left_camera_, qOverload<int>(&QComboBox::activated), this, [this](int) { sourceFromCameras(); });
  connect(right_camera_, qOverload<int>(&QComboBox::activated), this, [this](int) { sourceFromCameras(); });
  connect(refresh_, &QPushButton::clicked, this, &LiveSourceDialog::refresh);
  connect(source_, &QLineEdit::textChanged, this, [this]() { updateState(); });
  for (QSpinBox* b : {width_, height_, x_, y_, packet_size_})
    connect(b, qOverload<int>(&QSpinBox::valueChanged), this, [this]() { updateState(); });
  for (QDoubleSpinBox* b : {fps_, exposure_, gain_, tolerance_})
    connect(b, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this]() { updateState(); });
  updateState();
}

void LiveSourceDialog::setRequest(const CaptureRequest& r) {
  source_->setText(QString::fromStdString(r.source));
  const QString s = source_->text();
  mode_->setCurrentIndex(s.startsWith("aravis-mixed:") || s.startsWith("v4l2-mixed:") ? kMixed
                         : s.startsWith("aravis:") || s.startsWith("v4l2:")          ? kStereo
                                                                                     : kOther);
  swap_fields_->setChecked(r.swap_fields);
  width_->setValue(r.width);
  height_->setValue(r.height);
  x_->setValue(r.x);
  y_->setValue(r.y);
  fps_->setValue(r.fps);
  pixel_format_->setCurrentText(QString::fromStdString(r.pixel_format));
  exposure_->setValue(r.exposure_us);
  gain_->setValue(r.gain < 0 ? -1 : r.gain);
  packet_size_->setValue(r.packet_size);
  trigger_->setCurrentIndex(r.trigger == "software" ? 1 : 0);
  tolerance_->setValue(r.tolerance_ms);
  realtime_->setChecked(r.realtime);
  camerasFromSource();
  updateState();
}

CaptureRequest LiveSourceDialog::request() const {
  CaptureRequest r;
  r.source = source_->text().trimmed().toStdString();
  r.swap_fields = swap_fields_->isChecked();
  r.width = width_->value();
  r.height = height_->value();
  r.x = x_->value();
  r.y = y_->value();
  r.fps = fps_->value();
  r.pixel_format = pixel_format_->currentText().trimmed().toStdString();
  r.exposure_us = exposure_->value();
  r.gain = gain_->value() < 0 ? -1 : gain_->value();
  r.packet_size = packet_size_->value();
  r.trigger = trigger_->currentData().toString().toStdString();
  r.tolerance_ms = tolerance_->value();
  r.realtime = realtime_->isChecked();
  return r;
}

void LiveSourceDialog::setCameras(const std::vector<FoundCamera>& cameras) {
  cameras_ = cameras;
  for (QComboBox* box : {left_camera_, right_camera_}) {
    box->clear();
    for (const FoundCamera& c : cameras_) {
      box->addItem(c.label, c.id);
      if (!c.details.isEmpty()) box->setItemData(box->count() - 1, c.details, Qt::ToolTipRole);
    }
    if (cameras_.empty()) box->addItem(tr("no camera found"));
  }
  if (cameras_.size() > 1) right_camera_->setCurrentIndex(1);
  camerasFromSource();
  updateState();
}

void LiveSourceDialog::refresh() {
  if (listing_) return;
  listing_ = true;
  refresh_->setEnabled(false);
  refresh_->setText(tr("Finding…"));
  // Discovery on a worker that owns nothing of the dialog: the result is picked up by a
  // timer, and a closed dialog simply never picks it up. A background job, so that the
  // app waits for it before it exits (no Aravis call outlives main).
  struct Result {
    std::mutex mutex;
    std::optional<std::vector<FoundCamera>> cameras;
  };
  auto result = std::make_shared<Result>();
  runInBackground([result]() {
    std::vector<FoundCamera> found;
    try {
      found = listCameras();
    } catch (const std::exception&) {
      // Nothing listed: the source text still works.
    }
    std::lock_guard lock(result->mutex);
    result->cameras = std::move(found);
  });
  auto* timer = new QTimer(this);
  connect(timer, &QTimer::timeout, this, [this, timer, result]() {
    std::optional<std::vector<FoundCamera>> cameras;
    {
      std::lock_guard lock(result->mutex);
      cameras.swap(result->cameras);
    }
    if (!cameras) return;
    timer->deleteLater();
    listing_ = false;
    refresh_->setEnabled(true);
    refresh_->setText(tr("Find cameras"));
    setCameras(*cameras);
    emit camerasListed(static_cast<int>(cameras_.size()));
  });
  timer->start(50);
}

void LiveSourceDialog::camerasFromSource() {
  std::vector<std::string> ids;
  try {
    ids = parseSourceSpec(source_->text().trimmed().toStdString()).ids;
  } catch (const std::exception&) {
    return;  // not a camera source (yet): the combos stay as they are
  }
  QComboBox* boxes[2] = {left_camera_, right_camera_};
  for (std::size_t i = 0; i < ids.size() && i < 2; ++i) {
    const int at = boxes[i]->findData(QString::fromStdString(ids[i]));
    if (at >= 0) boxes[i]->setCurrentIndex(at);
  }
}

void LiveSourceDialog::sourceFromCameras() {
  const int mode = mode_->currentIndex();
  if (mode != kOther && !cameras_.empty()) {
    const int l = left_camera_->currentIndex(), r = right_camera_->currentIndex();
    if (l >= 0 && l < int(cameras_.size())) {
      const FoundCamera* right = mode == kStereo && r >= 0 && r < int(cameras_.size()) ? &cameras_[r] : nullptr;
      if (mode == kMixed || right) source_->setText(sourceForCameras(cameras_[l], right));
    }
  }
  updateState();
}

QString LiveSourceDialog::problem() const {
  if (mode_->currentIndex() == kStereo && !cameras_.empty() && source_->text().isEmpty())
    return tr("The two cameras of a stereo pair must be of one backend (both Aravis or both V4L2)");
  try {
    request().check();
  } catch (const std::exception& e) {
    return QString::fromStdString(e.what());
  }
  return {};
}

void LiveSourceDialog::updateState() {
  const int mode = mode_->currentIndex();
  left_camera_->setEnabled(mode != kOther && !cameras_.empty());
  right_camera_->setVisible(mode == kStereo);
  right_label_->setVisible(mode == kStereo);
  swap_fields_->setEnabled(mode != kStereo);
  const QString why = problem();
  problem_->setText(why);
  problem_->setVisible(!why.isEmpty());
  if (QPushButton* open = buttons_->button(QDialogButtonBox::Open)) open->setEnabled(why.isEmpty());
}

}  // namespace fslab::ui

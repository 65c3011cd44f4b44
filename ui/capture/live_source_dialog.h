// File → Open live cameras: the cameras this machine sees (Aravis and V4L2, listed on a
// worker as `fslab-cli cameras` lists them: GigE discovery can take a second) and the
// settings `fslab-cli record` takes, as one CaptureRequest. A stereo pair is two
// cameras of one backend; a mixed camera is one camera whose frames hold both views
// (swap: the left camera in the odd rows). The SOURCE text stays editable for recordings,
// synthetic scenes and cameras that are not listed. OK is refused, with the reason shown,
// until the request passes CaptureRequest::check().
#pragma once

#include <vector>

#include <QDialog>

#include "core/capture/source_spec.h"

class QCheckBox;
class QComboBox;
class QDialogButtonBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace fslab::ui {

// One camera found: how SOURCE names it and what the list shows.
struct FoundCamera {
  enum class Backend { Aravis, V4l2 } backend = Backend::Aravis;
  QString id;     // Aravis id or /dev/videoN
  QString label;  // "Aravis-Fake-GV01 (Aravis Fake, GigEVision 127.0.0.1)"
  QString details;  // the list's tooltip: a V4L2 device's formats and sizes
};

// The SOURCE text for `left` and `right` (stereo) or `left` alone (mixed). Cameras of two
// backends cannot pair: empty then.
QString sourceForCameras(const FoundCamera& left, const FoundCamera* right);

class LiveSourceDialog : public QDialog {
  Q_OBJECT

 public:
  explicit LiveSourceDialog(const CaptureRequest& initial, QWidget* parent = nullptr);

  CaptureRequest request() const;
  void setRequest(const CaptureRequest& request);
  // The cameras listed (for tests: setCameras() instead of discovery).
  void setCameras(const std::vector<FoundCamera>& cameras);
  const std::vector<FoundCamera>& cameras() const { return cameras_; }
  // Lists the cameras again on a worker; camerasListed() when done.
  void refresh();
  // "" when the request is acceptable, else the reason (shown under the form).
  QString problem() const;

 signals:
  void camerasListed(int count);

 private:
  void sourceFromCameras();   // the chosen cameras into the SOURCE text
  void camerasFromSource();   // the SOURCE text's cameras selected in the lists
  void updateState();

  std::vector<FoundCamera> cameras_;
  QComboBox* mode_;
  QComboBox* left_camera_;
  QComboBox* right_camera_;
  QLabel* right_label_;
  QPushButton* refresh_;
  QLineEdit* source_;
  QCheckBox* swap_fields_;
  QSpinBox* width_;
  QSpinBox* height_;
  QSpinBox* x_;
  QSpinBox* y_;
  QDoubleSpinBox* fps_;
  QComboBox* pixel_format_;
  QDoubleSpinBox* exposure_;
  QDoubleSpinBox* gain_;
  QSpinBox* packet_size_;
  QComboBox* trigger_;
  QDoubleSpinBox* tolerance_;
  QCheckBox* realtime_;
  QLabel* problem_;
  QDialogButtonBox* buttons_;
  bool listing_ = false;
};

}  // namespace fslab::ui

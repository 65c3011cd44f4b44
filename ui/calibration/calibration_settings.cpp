#include "ui/calibration/calibration_settings.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSpinBox>
#include <QVBoxLayout>

#include "core/io/landmarks.h"

namespace fslab::ui {
namespace {

QDoubleSpinBox* metresBox(double value) {
  auto* box = new QDoubleSpinBox;
  box->setDecimals(4);
  box->setRange(0.0001, 10.0);
  box->setSingleStep(0.001);
  box->setSuffix(QStringLiteral(" m"));
  box->setValue(value);
  return box;
}

}  // namespace

CalibrationSettings::CalibrationSettings(QWidget* parent)
    : QWidget(parent),
      kind_(new QComboBox),
      cols_(new QSpinBox),
      rows_(new QSpinBox),
      size_label_(new QLabel),
      square_m_(metresBox(0.039)),
      marker_m_(metresBox(0.03)),
      dictionary_(new QComboBox),
      model_(new QComboBox),
      terms_(new QSpinBox),
      drop_outliers_(new QCheckBox(tr("Drop outlier views and stereo outlier pairs"))),
      fix_intrinsics_(new QCheckBox(tr("Stereo keeps each camera's intrinsics"))) {
  kind_->addItem(tr("Checkerboard"), int(BoardSpec::Kind::kCheckerboard));
  kind_->addItem(tr("ChArUco"), int(BoardSpec::Kind::kCharuco));
  for (QSpinBox* s : {cols_, rows_}) s->setRange(2, 99);
  cols_->setValue(8);
  rows_->setValue(6);
  for (const char* bits : {"4X4", "5X5", "6X6", "7X7"}) {
    for (const char* n : {"50", "100", "250", "1000"}) {
      const std::string name = std::string("DICT_") + bits + "_" + n;
      if (arucoDictionaryFromName(name)) dictionary_->addItem(QString::fromStdString(name));
    }
  }
  dictionary_->setCurrentText(QStringLiteral("DICT_5X5_100"));
  for (ModelType t : allModelTypes()) {
    if (t == ModelType::kOcam) continue;  // imported (fslab-cli convert), not calibrated
    model_->addItem(QString::fromUtf8(modelTypeName(t).data(), int(modelTypeName(t).size())), int(t));
  }
  terms_->setRange(1, 9);
  setOptions(CalibOptions{});

  auto* board_box = new QGroupBox(tr("Board"));
  auto* board_form = new QFormLayout(board_box);
  board_form->addRow(tr("Type"), kind_);
  auto* size_row = new QHBoxLayout;
  size_row->addWidget(cols_);
  size_row->addWidget(new QLabel(QStringLiteral("×")));
  size_row->addWidget(rows_);
  board_form->addRow(size_label_, size_row);
  board_form->addRow(tr("Square"), square_m_);
  board_form->addRow(tr("Marker"), marker_m_);
  board_form->addRow(tr("Dictionary"), dictionary_);

  auto* model_box = new QGroupBox(tr("Model"));
  auto* model_form = new QFormLayout(model_box);
  model_form->addRow(tr("Model"), model_);
  model_form->addRow(tr("Polynomial terms"), terms_);
  model_form->addRow(drop_outliers_);
  model_form->addRow(fix_intrinsics_);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(board_box);
  layout->addWidget(model_box);

  connect(kind_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    updateEnabled();
    emit boardChanged();
  });
  for (QSpinBox* s : {cols_, rows_}) connect(s, qOverload<int>(&QSpinBox::valueChanged), this, &CalibrationSettings::boardChanged);
  for (QDoubleSpinBox* s : {square_m_, marker_m_}) {
    connect(s, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &CalibrationSettings::boardChanged);
  }
  connect(dictionary_, &QComboBox::currentTextChanged, this, &CalibrationSettings::boardChanged);
  connect(model_, qOverload<int>(&QComboBox::currentIndexChanged), this, &CalibrationSettings::updateEnabled);
  updateEnabled();
}

void CalibrationSettings::updateEnabled() {
  const bool charuco = kind_->currentData().toInt() == int(BoardSpec::Kind::kCharuco);
  size_label_->setText(charuco ? tr("Squares") : tr("Inner corners"));
  marker_m_->setEnabled(charuco);
  dictionary_->setEnabled(charuco);
  terms_->setEnabled(model_->currentData().toInt() == int(ModelType::kPolynomial));
}

BoardSpec CalibrationSettings::board() const {
  const bool charuco = kind_->currentData().toInt() == int(BoardSpec::Kind::kCharuco);
  QString text = QStringLiteral("%1:%2x%3:%4")
                     .arg(charuco ? "charuco" : "checkerboard")
                     .arg(cols_->value())
                     .arg(rows_->value())
                     .arg(square_m_->value(), 0, 'g', 10);
  if (charuco) text += QStringLiteral(":%1:%2").arg(marker_m_->value(), 0, 'g', 10).arg(dictionary_->currentText());
  return BoardSpec::parse(text.toStdString());
}

void CalibrationSettings::setBoard(const BoardSpec& board) {
  const bool charuco = board.kind == BoardSpec::Kind::kCharuco;
  kind_->setCurrentIndex(charuco ? 1 : 0);
  cols_->setValue(board.cols);
  rows_->setValue(board.rows);
  square_m_->setValue(board.square_m);
  if (charuco) {
    marker_m_->setValue(board.marker_m);
    dictionary_->setCurrentText(QString::fromStdString(board.dictionary));
  }
}

CalibOptions CalibrationSettings::options() const {
  CalibOptions opt;
  opt.model = static_cast<ModelType>(model_->currentData().toInt());
  opt.polynomial_terms = terms_->value();
  opt.drop_outliers = drop_outliers_->isChecked();
  opt.stereo_fix_intrinsics = fix_intrinsics_->isChecked();
  return opt;
}

void CalibrationSettings::setOptions(const CalibOptions& options) {
  model_->setCurrentIndex(model_->findData(int(options.model)));
  terms_->setValue(options.polynomial_terms);
  drop_outliers_->setChecked(options.drop_outliers);
  fix_intrinsics_->setChecked(options.stereo_fix_intrinsics);
}

}  // namespace fslab::ui

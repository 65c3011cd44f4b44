// The floor heights as numbers a user reads: the top-view heat map of the world-grid
// heights beside the profile along a section dragged on it (paper Figs. 11/12). Each new
// computation replaces the "current" curves; "Keep" adds the current result as a named
// series (another pose, other parameters) that stays overlaid until cleared. For demo
// scenes the truth is drawn too. Until the user draws a section, the section runs along
// the target area's length through its centre and follows the area. The map shows the
// heights or their sigma (a layer chosen below it); the profile's measured samples carry
// +-1 sigma error bars. A frame with warnings (floor_warnings.h) lists them in amber
// above the map.
#pragma once

#include <functional>
#include <memory>
#include <optional>

#include <QWidget>

#include "core/io/floor_params.h"

class QComboBox;
class QLabel;
class QPushButton;

namespace fslab::ui {

struct FloorComputation;
class HeightMapView;
class ProfileView;

class HeightsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit HeightsPanel(QWidget* parent = nullptr);

  HeightMapView* heightMap() const { return map_; }
  ProfileView* profile() const { return profile_; }

  void showComputation(const std::shared_ptr<const FloorComputation>& c);
  // The true height at (X, Z), or an empty function (real scenes).
  void setTruth(std::function<double(double, double)> height_at);
  void clear();
  int keptCount() const { return kept_; }
  // The amber warnings' text ("" when the shown frame has none).
  QString warningsText() const;
  QComboBox* layerBox() const { return layer_; }

 public slots:
  // Keeps the current result in the profile as "kept N".
  void keepCurrent();
  void clearKept();

 private:
  HeightMapView* map_;
  ProfileView* profile_;
  QLabel* hover_;
  QLabel* warnings_;
  QComboBox* layer_;
  QPushButton* keep_;
  std::shared_ptr<const FloorComputation> current_;
  std::optional<TargetArea> sectioned_area_;  // the area the default section was made for
  bool user_section_ = false;
  int kept_ = 0;
};

}  // namespace fslab::ui

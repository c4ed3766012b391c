// PrioritizationPanel: the ten performance weights w (thesis 3.6) the behavior configurator
// ranks behaviors with, edited live or chosen from presets (Table 5.2 "path_following", the
// efficiency / stability / vibration variants of thesis 5.3.3 and the accuracy one of 7.2).
#pragma once

#include <QString>
#include <QWidget>
#include <array>
#include <vector>

#include "widgets/widget_types.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QSlider;

namespace ebba::widgets {

struct PrioritizationPreset {
  QString name;
  Weights weights{};
};

class PrioritizationPanel : public QWidget {
  Q_OBJECT
 public:
  // names: the ten performance features in thesis order (velocity_x ... vibration).
  explicit PrioritizationPanel(const std::vector<FeatureSpec>& features = {},
                               QWidget* parent = nullptr);

  // The built-in presets: path_following (Table 5.2), efficiency (w_epd = 1), stability
  // (w_ssm = 1), vibration (w_vibration = 1), accuracy (w_ssm = w_epd = w_vibration = 0).
  static std::vector<PrioritizationPreset> builtinPresets();

  void setFeatures(const std::vector<FeatureSpec>& features);
  // Replaces the preset list (the combo keeps a leading "custom" entry).
  void setPresets(const std::vector<PrioritizationPreset>& presets);
  // Shows w without emitting; the combo shows the matching preset or "custom".
  void setWeights(const Weights& w);
  const Weights& weights() const { return weights_; }
  // Selects a preset by name as if the operator did (emits). False if unknown.
  bool selectPreset(const QString& name);
  QString currentPreset() const;

  QDoubleSpinBox* spinBox(int i) const { return spins_[i]; }
  QSlider* slider(int i) const { return sliders_[i]; }
  QComboBox* presetCombo() const { return combo_; }

 signals:
  void prioritizationChanged(const ebba::widgets::Weights& w);

 private:
  void commit(int i, double v);
  void refresh();
  void onPresetActivated(int index);

  Weights weights_{};
  std::vector<PrioritizationPreset> presets_;
  QComboBox* combo_ = nullptr;
  std::array<QLabel*, kWeightCount> names_{};
  std::array<QSlider*, kWeightCount> sliders_{};
  std::array<QDoubleSpinBox*, kWeightCount> spins_{};
};

}  // namespace ebba::widgets

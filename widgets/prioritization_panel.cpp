#include "widgets/prioritization_panel.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QLabel>
#include <QSlider>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include "widgets/scroll_body.h"

#include "widgets/input_safety.h"

namespace ebba::widgets {

namespace {

constexpr int kSliderSteps = 100;
const char* kDefaultNames[kWeightCount] = {
    "velocity_x", "velocity_y", "velocity_rot", "body_height", "body_width",
    "ssm",        "dsa",        "power",        "epd",         "vibration"};

bool sameWeights(const Weights& a, const Weights& b) {
  for (int i = 0; i < kWeightCount; ++i) {
    if (std::abs(a[i] - b[i]) > 1e-9) return false;
  }
  return true;
}

}  // namespace

std::vector<PrioritizationPreset> PrioritizationPanel::builtinPresets() {
  // Table 5.2: w_vel = [0.8, 0.2, 1.0], w_posture = [0, 0], w_ssm = 0.1, w_dsa = 0, w_pow = 0,
  // w_epd = 0.1, w_vibe = 0.1. Thesis 5.3.3 derives the efficiency and stability weightings by
  // raising w_epd resp. w_ssm to 1.0; the vibration weighting does the same for w_vibe, and the
  // accuracy weighting of 7.2 (acc_prio) keeps only the velocity weights (w_ssm = w_epd =
  // w_vibe = 0). EBBA's scores weighting ranks by the features behind the run's scores (5.3.1):
  // w_dsa = w_epd = 1.0 on top of Table 5.2. The same table as adaptation::Prioritization::preset
  // (a GUI test compares).
  const Weights path = {0.8, 0.2, 1.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.1, 0.1};
  Weights efficiency = path, stability = path, vibration = path, accuracy = path, scores = path;
  efficiency[8] = 1.0;
  stability[5] = 1.0;
  vibration[9] = 1.0;
  accuracy[5] = accuracy[8] = accuracy[9] = 0.0;
  scores[6] = scores[8] = 1.0;
  return {{"path_following", path}, {"efficiency", efficiency}, {"stability", stability},
          {"vibration", vibration}, {"accuracy", accuracy},     {"scores", scores}};
}

PrioritizationPanel::PrioritizationPanel(const std::vector<FeatureSpec>& features, QWidget* parent)
    : QWidget(parent) {
  qRegisterMetaType<Weights>();
  setObjectName("prioritizationPanel");
  auto* layout = new QVBoxLayout(scrollBody(this));
  layout->setContentsMargins(4, 4, 4, 4);

  auto* form = new QFormLayout;
  combo_ = new QComboBox;
  combo_->setObjectName("prioritizationPreset");
  combo_->setToolTip(tr("Performance prioritization presets (thesis Table 5.2 and 5.3.3)"));
  form->addRow(tr("Preset"), combo_);
  layout->addLayout(form);
  connect(combo_, QOverload<int>::of(&QComboBox::activated), this,
          &PrioritizationPanel::onPresetActivated);

  auto* grid = new QGridLayout;
  grid->setVerticalSpacing(2);
  grid->setColumnStretch(1, 1);
  for (int i = 0; i < kWeightCount; ++i) {
    names_[i] = new QLabel(kDefaultNames[i]);
    sliders_[i] = new QSlider(Qt::Horizontal);
    sliders_[i]->setRange(0, kSliderSteps);
    sliders_[i]->setPageStep(10);
    spins_[i] = new QDoubleSpinBox;
    spins_[i]->setRange(0.0, 1.0);
    spins_[i]->setDecimals(2);
    spins_[i]->setSingleStep(0.05);
    spins_[i]->setKeyboardTracking(false);
    spins_[i]->setToolTip(tr("weight 0..1 (0: ignored)"));
    grid->addWidget(names_[i], i, 0);
    grid->addWidget(sliders_[i], i, 1);
    grid->addWidget(spins_[i], i, 2);
    connect(sliders_[i], &QSlider::valueChanged, this, [this, i](int pos) {
      const double v = static_cast<double>(pos) / kSliderSteps;
      if (sliders_[i]->isSliderDown()) {
        const QSignalBlocker block(spins_[i]);
        spins_[i]->setValue(v);
      } else {
        commit(i, v);
      }
    });
    connect(sliders_[i], &QSlider::sliderReleased, this,
            [this, i] { commit(i, static_cast<double>(sliders_[i]->value()) / kSliderSteps); });
    connect(spins_[i], QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
            [this, i](double v) { commit(i, v); });
  }
  layout->addLayout(grid);
  layout->addStretch(1);
  setFeatures(features);
  setPresets(builtinPresets());
  weights_ = builtinPresets().front().weights;
  refresh();
  // The wheel over a weight while scrolling never changes the configurator's ranking.
  guardWheel(this);
  guardComboKeys(combo_);
  fitScrollBody(this, 140);
}

void PrioritizationPanel::setFeatures(const std::vector<FeatureSpec>& features) {
  for (int i = 0; i < kWeightCount; ++i) {
    const QString name = i < static_cast<int>(features.size())
                             ? QString::fromStdString(features[i].name)
                             : QString(kDefaultNames[i]);
    const QString tip = i < static_cast<int>(features.size())
                            ? tr("weight of %1").arg(labelOf(features[i]))
                            : tr("weight of %1").arg(name);
    names_[i]->setText(name);
    names_[i]->setToolTip(tip);
    sliders_[i]->setToolTip(tip);
    sliders_[i]->setObjectName("weightSlider_" + name);
    spins_[i]->setObjectName("weight_" + name);
  }
}

void PrioritizationPanel::setPresets(const std::vector<PrioritizationPreset>& presets) {
  presets_ = presets;
  const QSignalBlocker block(combo_);
  combo_->clear();
  combo_->addItem(tr("custom"));
  for (const auto& p : presets_) combo_->addItem(p.name);
  refresh();
}

void PrioritizationPanel::setWeights(const Weights& w) {
  for (int i = 0; i < kWeightCount; ++i) weights_[i] = std::clamp(w[i], 0.0, 1.0);
  refresh();
}

bool PrioritizationPanel::selectPreset(const QString& name) {
  const int index = combo_->findText(name);
  if (index <= 0) return false;
  combo_->setCurrentIndex(index);
  onPresetActivated(index);
  return true;
}

QString PrioritizationPanel::currentPreset() const {
  return combo_->currentText();
}

void PrioritizationPanel::onPresetActivated(int index) {
  if (index <= 0 || index > static_cast<int>(presets_.size())) return;
  weights_ = presets_[index - 1].weights;
  refresh();
  emit prioritizationChanged(weights_);
}

void PrioritizationPanel::commit(int i, double v) {
  v = std::clamp(std::round(v * 100.0) / 100.0, 0.0, 1.0);
  if (std::abs(weights_[i] - v) < 1e-9) {
    refresh();
    return;
  }
  weights_[i] = v;
  refresh();
  emit prioritizationChanged(weights_);
}

void PrioritizationPanel::refresh() {
  for (int i = 0; i < kWeightCount; ++i) {
    const QSignalBlocker b1(sliders_[i]);
    const QSignalBlocker b2(spins_[i]);
    sliders_[i]->setValue(static_cast<int>(std::lround(weights_[i] * kSliderSteps)));
    spins_[i]->setValue(weights_[i]);
    QFont f = names_[i]->font();
    f.setBold(weights_[i] > 0.0);
    names_[i]->setFont(f);
  }
  int match = 0;
  for (size_t p = 0; p < presets_.size(); ++p) {
    if (sameWeights(presets_[p].weights, weights_)) {
      match = static_cast<int>(p) + 1;
      break;
    }
  }
  const QSignalBlocker block(combo_);
  combo_->setCurrentIndex(match);
}

}  // namespace ebba::widgets

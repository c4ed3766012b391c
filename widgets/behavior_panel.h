// BehaviorPanel: the 19 behavior parameters (thesis Appendix) as grouped slider/spin-box rows
// for manual gait tuning; it sends an edit only when the operator commits it (slider release,
// Enter), marks what differs from the default, and shows the configurator's choice read-only.
#pragma once

#include <QWidget>
#include <array>
#include <vector>

#include "control/behavior.h"
#include "widgets/widget_types.h"

class QCheckBox;
class QDoubleSpinBox;
class QGridLayout;
class QLabel;
class QSlider;
class QToolButton;
class QWidget;

namespace ebba::widgets {

class BehaviorPanel : public QWidget {
  Q_OBJECT
 public:
  enum class Target { Default, Min, Max };

  explicit BehaviorPanel(QWidget* parent = nullptr);

  // Limits, defaults and units of the robot; shows the defaults. Until then the panel is disabled.
  void setSchema(const control::BehaviorSchema& schema);
  const control::BehaviorSchema& schema() const { return schema_; }
  // Shows b (clamped to the limits) without emitting. Rows the operator is dragging or typing
  // in keep their edit.
  void setBehavior(const control::Behavior& b);
  const control::Behavior& behavior() const { return behavior_; }
  // Autonomous mode: shows the configurator's live choice; nothing can be edited.
  void setReadOnly(bool read_only);
  bool isReadOnly() const { return read_only_; }

  // Sets the rows to their default, minimum or maximum and emits behaviorEdited once.
  void apply(const std::vector<int>& params, Target target);
  // Parameters whose selection box is checked.
  std::vector<int> selectedParams() const;
  // Whether the row of a parameter is marked as differing from its default.
  bool isMarkedModified(int param) const;

  // Presets (YAML name: value). Without a dialog; false and *message on failure. Loading emits
  // behaviorEdited; *message then lists clamped values, if any.
  bool savePreset(const QString& file, QString* message = nullptr) const;
  bool loadPreset(const QString& file, QString* message = nullptr);
  void setPresetDirectory(const QString& dir) { preset_dir_ = dir; }

  QSlider* slider(int param) const { return rows_[param].slider; }
  QDoubleSpinBox* spinBox(int param) const { return rows_[param].spin; }

 signals:
  // The operator committed a change; b is the complete, clamped behavior.
  void behaviorEdited(const ebba::control::Behavior& b);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  struct Row {
    QCheckBox* name = nullptr;
    QLabel* min = nullptr;
    QSlider* slider = nullptr;
    QLabel* max = nullptr;
    QDoubleSpinBox* spin = nullptr;
    QLabel* unit = nullptr;
    QToolButton* reset = nullptr;
    int decimals = 3;
  };

  QWidget* buildToolbar();
  QWidget* buildGroup(const QString& title, const std::vector<control::Param>& params);
  void buildRow(QGridLayout* grid, int line, int param);
  void showRowMenu(int param, const QPoint& global_pos);
  // Commits a value of one row (from its slider or spin box): clamps, shows, emits if changed.
  void commit(int param, double value);
  void showRow(int param);
  void updateMarks();
  int toSlider(int param, double v) const;
  double fromSlider(int param, int pos) const;
  double rounded(int param, double v) const;
  void onSavePreset();
  void onLoadPreset();

  control::BehaviorSchema schema_;
  control::Behavior behavior_;
  std::array<Row, control::kBehaviorSize> rows_{};
  bool have_schema_ = false;
  bool read_only_ = false;
  QString preset_dir_;
  QLabel* banner_ = nullptr;
  QWidget* scroll_ = nullptr;
  int wide_width_ = 0;  // scroll area width from which the min / max labels are shown
  QLabel* status_ = nullptr;
  QToolButton* load_ = nullptr;
  std::vector<QToolButton*> edit_buttons_;
};

}  // namespace ebba::widgets

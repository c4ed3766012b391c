// Input safety for the station's panels: value widgets that change on the mouse wheel only when
// they have the focus, combos that never change on a stray arrow or letter key, and a visible
// focus frame, so that scrolling a panel or driving the robot never edits a parameter by accident.
#pragma once

#include <QPointer>
#include <QWidget>

namespace ebba::widgets {

// Sliders, spin boxes and combo boxes under root (root included) take the wheel only while they
// have the keyboard focus; otherwise the wheel goes on to their parent (e.g. scrolls the panel).
// They no longer take the focus from the wheel (Qt::WheelFocus becomes Qt::StrongFocus).
// Widgets created under root later are not covered: call it again after adding them.
void guardWheel(QWidget* root);

// A combo box that changes only through its popup (mouse, or F4 / Alt+Down then the popup's
// keys): arrows, Page keys, Home/End, Space and letters are not the combo's and go on to its
// parent (e.g. the window, which may drive with them). The wheel never changes it.
void guardComboKeys(QWidget* combo);

// Buttons and check boxes under root take the focus by Tab only, never by a click, so that a
// Space pressed after clicking them (the drive's stop key) does not press them again.
void tabFocusOnlyButtons(QWidget* root);

// A focus frame: a 2 px outline drawn over whichever widget in window has the keyboard focus
// (a transparent child of the window, raised above the others; it ignores the mouse). Every
// window that shows a guarded widget (guardWheel, guardComboKeys) gets one by itself.
class FocusHighlight : public QWidget {
  Q_OBJECT
 public:
  // Starts following the focus inside window (its descendants). Returns the frame (a child of
  // window). Idempotent per window.
  static FocusHighlight* install(QWidget* window);

  // The widget framed now (nullptr: none in this window has the focus).
  QWidget* target() const { return target_; }
  QColor colour() const { return colour_; }

 protected:
  void paintEvent(QPaintEvent* event) override;
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  explicit FocusHighlight(QWidget* window);
  void follow(QWidget* now);
  void place();

  QPointer<QWidget> target_;
  QRect frame_;  // the whole outline in local coordinates (may extend past the clip)
  QColor colour_{0x1f, 0x77, 0xd4};
};

}  // namespace ebba::widgets

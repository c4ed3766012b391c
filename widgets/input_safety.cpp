#include "widgets/input_safety.h"

#include <QAbstractButton>
#include <QAbstractSlider>
#include <QAbstractSpinBox>
#include <QApplication>
#include <QComboBox>
#include <QEvent>
#include <QKeyEvent>
#include <QPainter>
#include <QScrollBar>
#include <QWheelEvent>

namespace ebba::widgets {

namespace {

const char* kNoWheel = "ebbaNoWheel";
const char* kHighlight = "ebbaFocusHighlight";

// One filter for all guarded widgets (a child of the application, so it outlives them).
class InputGuard : public QObject {
 public:
  static InputGuard* instance() {
    static QPointer<InputGuard> guard;
    if (!guard) guard = new InputGuard(QCoreApplication::instance());
    return guard;
  }

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override {
    auto* w = qobject_cast<QWidget*>(watched);
    if (!w) return false;
    if (event->type() == QEvent::Show) {
      // Wherever a guarded panel is shown (the station, a floating dock), focus is visible.
      FocusHighlight::install(w->window());
      return false;
    }
    if (event->type() == QEvent::Wheel) {
      if (w->property(kNoWheel).toBool() || !w->hasFocus()) {
        passToParents(w, static_cast<QWheelEvent*>(event));
        return true;
      }
      return false;
    }
    if (event->type() == QEvent::KeyPress && qobject_cast<QComboBox*>(w) &&
        w->property(kNoWheel).toBool()) {
      auto* key = static_cast<QKeyEvent*>(event);
      const bool alt = key->modifiers() & Qt::AltModifier;
      switch (key->key()) {
        case Qt::Key_Tab:
        case Qt::Key_Backtab:
        case Qt::Key_F4:
        case Qt::Key_Escape:
          return false;  // focus navigation and the popup stay the combo's
        case Qt::Key_Up:
        case Qt::Key_Down:
          if (alt) return false;  // opens the popup
          break;
        default:
          break;
      }
      event->ignore();  // on to the parent, as if the combo did not want it
      return true;
    }
    return false;
  }

 private:
  explicit InputGuard(QObject* parent) : QObject(parent) {}

  // Hands the wheel to the parents, nearest first, until one takes it (e.g. the viewport of the
  // scroll area the panel sits in). Qt itself propagates only spontaneous wheel events, and
  // only when the receiver ignores them; doing it here works for both and never twice.
  static void passToParents(QWidget* w, QWheelEvent* event) {
    QPointF pos = event->position();
    for (QWidget* p = w; p->parentWidget() && !p->isWindow(); p = p->parentWidget()) {
      pos += p->pos();
      QWidget* parent = p->parentWidget();
      QWheelEvent copy(pos, event->globalPosition(), event->pixelDelta(), event->angleDelta(),
                       event->buttons(), event->modifiers(), event->phase(), event->inverted(),
                       event->source());
      copy.ignore();
      QCoreApplication::sendEvent(parent, &copy);
      if (copy.isAccepted()) break;
    }
    event->accept();  // handled (by a parent, or by nobody)
  }
};

void guardOne(QWidget* w) {
  if (w->focusPolicy() == Qt::WheelFocus) w->setFocusPolicy(Qt::StrongFocus);
  w->removeEventFilter(InputGuard::instance());
  w->installEventFilter(InputGuard::instance());
}

}  // namespace

void guardWheel(QWidget* root) {
  if (!root) return;
  QList<QWidget*> all = root->findChildren<QWidget*>();
  all.prepend(root);
  for (QWidget* w : all) {
    // Scroll bars keep the wheel: scrolling is what it is for there.
    if ((qobject_cast<QAbstractSlider*>(w) && !qobject_cast<QScrollBar*>(w)) ||
        qobject_cast<QAbstractSpinBox*>(w) || qobject_cast<QComboBox*>(w)) {
      guardOne(w);
    }
  }
}

void guardComboKeys(QWidget* combo) {
  if (!combo) return;
  combo->setProperty(kNoWheel, true);
  guardOne(combo);
}

void tabFocusOnlyButtons(QWidget* root) {
  if (!root) return;
  for (QAbstractButton* b : root->findChildren<QAbstractButton*>()) {
    if (b->focusPolicy() != Qt::NoFocus) b->setFocusPolicy(Qt::TabFocus);
  }
}

FocusHighlight* FocusHighlight::install(QWidget* window) {
  if (!window) return nullptr;
  for (QObject* c : window->children()) {
    if (c->property(kHighlight).toBool()) return static_cast<FocusHighlight*>(c);
  }
  return new FocusHighlight(window);
}

FocusHighlight::FocusHighlight(QWidget* window) : QWidget(window) {
  setObjectName("focusHighlight");
  setProperty(kHighlight, true);
  setAttribute(Qt::WA_TransparentForMouseEvents);
  setAttribute(Qt::WA_NoSystemBackground);
  setFocusPolicy(Qt::NoFocus);
  hide();
  connect(qApp, &QApplication::focusChanged, this, [this](QWidget*, QWidget* now) { follow(now); });
  follow(QApplication::focusWidget());
}

void FocusHighlight::follow(QWidget* now) {
  QWidget* window = parentWidget();
  // Stop watching the old target and its ancestors.
  for (QWidget* w = target_; w && w != window; w = w->parentWidget()) w->removeEventFilter(this);
  target_ = nullptr;
  if (!now || now == window || !window->isAncestorOf(now)) {
    hide();
    return;
  }
  target_ = now;
  // Moving or resizing any ancestor (a dock, a scrolled panel) moves the frame with it.
  for (QWidget* w = target_; w && w != window; w = w->parentWidget()) w->installEventFilter(this);
  place();
}

void FocusHighlight::place() {
  QWidget* window = parentWidget();
  if (!target_ || !target_->isVisible()) {
    hide();
    return;
  }
  // The target's rect with a 2 px margin, clipped by every ancestor (scroll areas, docks).
  QRect r = target_->rect().adjusted(-3, -3, 3, 3);
  QPoint offset(0, 0);
  QWidget* w = target_;
  QRect clip = r;
  while (w && w != window) {
    QWidget* p = w->parentWidget();
    offset += w->pos();
    clip = clip.translated(w->pos()).intersected(p->rect());
    w = p;
  }
  if (clip.isEmpty()) {
    hide();
    return;
  }
  setGeometry(clip);
  // Paint the full frame in local coordinates (the part outside the clip is not shown).
  frame_ = QRect(r.translated(offset).topLeft() - clip.topLeft(), r.size());
  show();
  raise();
  update();
}

bool FocusHighlight::eventFilter(QObject* watched, QEvent* event) {
  switch (event->type()) {
    case QEvent::Move:
    case QEvent::Resize:
    case QEvent::Show:
    case QEvent::Hide:
      if (target_) place();
      break;
    default:
      break;
  }
  return QWidget::eventFilter(watched, event);
}

void FocusHighlight::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setPen(QPen(colour_, 2.0));
  p.setBrush(Qt::NoBrush);
  p.drawRoundedRect(QRectF(frame_).adjusted(1, 1, -1, -1), 3, 3);
}

}  // namespace ebba::widgets

#include "widgets/scroll_body.h"

#include <QScrollArea>
#include <QScrollBar>
#include <QVBoxLayout>
#include <algorithm>

namespace ebba::widgets {

QWidget* scrollBody(QWidget* panel) {
  auto* outer = new QVBoxLayout(panel);
  outer->setContentsMargins(0, 0, 0, 0);
  auto* scroll = new QScrollArea(panel);
  scroll->setObjectName(panel->objectName() + "Scroll");
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  auto* body = new QWidget;
  body->setObjectName(panel->objectName() + "Body");
  scroll->setWidget(body);
  outer->addWidget(scroll);
  return body;
}

void fitScrollBody(QWidget* panel, int min_height) {
  auto* scroll = panel->findChild<QScrollArea*>(QString(), Qt::FindDirectChildrenOnly);
  if (!scroll || !scroll->widget()) return;
  const QSize content = scroll->widget()->minimumSizeHint();
  scroll->setMinimumWidth(content.width() + scroll->verticalScrollBar()->sizeHint().width() + 2);
  scroll->setMinimumHeight(std::min(content.height(), min_height));
}

}  // namespace ebba::widgets

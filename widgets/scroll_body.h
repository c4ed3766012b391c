// Panels that scroll instead of forcing their height on a dock: the content sits in a vertical
// scroll area, so a short window squeezes a panel to a sensible minimum instead of overlapping
// the docks; the width stays the content's (no horizontal scrolling).
#pragma once

class QWidget;

namespace ebba::widgets {

// Puts a frameless vertical scroll area into panel (which must have no layout yet) and returns
// the widget to build the panel's content in.
QWidget* scrollBody(QWidget* panel);
// Call after building the content: the panel's minimum width becomes the content's (plus the
// scroll bar), its minimum height at most min_height.
void fitScrollBody(QWidget* panel, int min_height = 120);

}  // namespace ebba::widgets

# widgets: Qt widgets that draw what they are given.

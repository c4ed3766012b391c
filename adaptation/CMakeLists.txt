# adaptation: evaluation, context, knowledge bases, configurators. No sim/, no Qt.

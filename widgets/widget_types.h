// Plain value types the station's panels take and emit (feature specs, weights, behaviors), and
// their Qt meta-type declarations so they travel through signals and QSignalSpy.
#pragma once

#include <QMetaType>
#include <QString>
#include <array>
#include <string>
#include <vector>

#include "control/behavior.h"

namespace ebba::widgets {

// A named, displayed quantity (a performance or context feature, a behavior parameter): the
// panels get these as data so they do not depend on the adaptation layer.
struct FeatureSpec {
  std::string name;
  std::string unit;  // empty for dimensionless
  double min = 0.0;  // display / normalization range
  double max = 1.0;
};

// "name [unit]" or "name".
inline QString labelOf(const FeatureSpec& s) {
  const QString n = QString::fromStdString(s.name);
  return s.unit.empty() ? n : QStringLiteral("%1 [%2]").arg(n, QString::fromStdString(s.unit));
}

// The ten performance weights w (thesis 3.6, Table 5.2), in performance-feature order.
constexpr int kWeightCount = 10;
using Weights = std::array<double, kWeightCount>;

}  // namespace ebba::widgets

Q_DECLARE_METATYPE(ebba::control::Behavior)
Q_DECLARE_METATYPE(ebba::widgets::Weights)

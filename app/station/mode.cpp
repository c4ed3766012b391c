#include "app/station/mode.h"

#include "core/input_error.h"

namespace ebba::app {

const std::array<ModeInfo, 3>& modes() {
  static const std::array<ModeInfo, 3> table{{
      {Mode::Manual, "manual", "manual", false},
      {Mode::CaseBased, "cbr", "autonomous case-based", true},
      {Mode::ModelBased, "model", "autonomous model-based", true},
  }};
  return table;
}

const ModeInfo& info(Mode m) {
  switch (m) {
    case Mode::Manual:
      return modes()[0];
    case Mode::CaseBased:
      return modes()[1];
    case Mode::ModelBased:
      return modes()[2];
  }
  throw InputError("mode: unknown value");  // unreachable for valid enumerators
}

Mode parseMode(const std::string& name, const std::string& field) {
  std::string names;
  for (const ModeInfo& m : modes()) {
    if (name == m.name) return m.mode;
    names += std::string(names.empty() ? "" : ", ") + m.name;
  }
  throw InputError(field + ": unknown mode '" + name + "' (one of " + names + ")");
}

}  // namespace ebba::app

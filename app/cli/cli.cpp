#include "app/cli/cli.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

#include "core/input_error.h"
#include "core/number_text.h"

namespace ebba::app {

void writeReportFile(const std::string& path, const nlohmann::json& j) {
  std::ofstream f(path);
  if (!f) throw InputError(path, 0, "cannot write the report");
  f << j.dump(2) << "\n";
  f.close();
  if (!f) throw InputError(path, 0, "the report could not be written in full");
}

std::map<std::string, CommandInfo>& commandRegistry() {
  static std::map<std::string, CommandInfo> registry;
  return registry;
}

CommandRegistrar::CommandRegistrar(const std::string& name, const std::string& summary,
                                   const std::string& usage, CommandFn fn) {
  commandRegistry()[name] = CommandInfo{name, summary, usage, std::move(fn)};
}

std::map<std::string, CommandInfo>& benchRegistry() {
  static std::map<std::string, CommandInfo> registry;
  return registry;
}

BenchRegistrar::BenchRegistrar(const std::string& name, const std::string& summary, CommandFn fn) {
  benchRegistry()[name] = CommandInfo{name, summary, "ebba bench " + name, std::move(fn)};
}

std::vector<std::string> takePackagePath(std::vector<std::string>& args) {
  std::vector<std::string> dirs, rest;
  auto addList = [&](const std::string& v) {
    size_t start = 0;
    while (start <= v.size()) {
      const size_t colon = v.find(':', start);
      const std::string d = v.substr(start, colon == std::string::npos ? colon : colon - start);
      if (!d.empty()) dirs.push_back(d);
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  };
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--package-path") {
      if (i + 1 >= args.size() || args[i + 1].rfind("--", 0) == 0 || args[i + 1].empty()) {
        throw InputError("option --package-path needs a folder (DIR[:DIR...])");
      }
      addList(args[++i]);
    } else if (a.rfind("--package-path=", 0) == 0) {
      const std::string v = a.substr(15);
      if (v.empty()) throw InputError("option --package-path needs a folder (DIR[:DIR...])");
      addList(v);
    } else {
      rest.push_back(a);
    }
  }
  args = rest;
  return dirs;
}

Args::Args(const std::vector<std::string>& args, const std::string& command) : command_(command) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) == 0 && a.size() > 2) {
      std::string key = a.substr(2), value;
      const auto eq = key.find('=');
      if (eq != std::string::npos) {
        value = key.substr(eq + 1);
        key = key.substr(0, eq);
      } else if (i + 1 < args.size() && args[i + 1].rfind("--", 0) != 0) {
        value = args[++i];
      }
      if (values_.count(key)) throw InputError(command_ + ": option --" + key + " given twice");
      values_[key] = value;
      used_[key] = false;
    } else {
      positional_.push_back(a);
    }
  }
}

bool Args::has(const std::string& name) const {
  return values_.count(name) > 0;
}

bool Args::flag(const std::string& name) {
  auto it = values_.find(name);
  if (it == values_.end()) return false;
  used_[name] = true;
  // "--flag positional": the value read after a flag belongs to the positionals.
  if (!it->second.empty() && it->second != "true") positional_.push_back(it->second);
  return true;
}

std::string Args::str(const std::string& name, const std::string& def) {
  auto it = values_.find(name);
  if (it == values_.end()) return def;
  used_[name] = true;
  if (it->second.empty()) throw InputError(command_ + ": option --" + name + " needs a value");
  return it->second;
}

bool Args::onOff(const std::string& name, bool def) {
  const std::string v = str(name, def ? "on" : "off");
  if (v != "on" && v != "off")
    throw InputError(command_ + ": --" + name + " must be on or off, got '" + v + "'");
  return v == "on";
}

std::string Args::required(const std::string& name) {
  if (!has(name)) throw InputError(command_ + ": missing option --" + name);
  return str(name, "");
}

double Args::num(const std::string& name, double def) {
  if (!has(name)) return def;
  const std::string s = str(name, "");
  const auto v = parseDouble(s);
  if (!v || !std::isfinite(*v)) {
    throw InputError(command_ + ": option --" + name + ": '" + s + "' is not a number");
  }
  return *v;
}

double Args::num(const std::string& name, double def, double min, double max) {
  if (!has(name)) return def;
  const double v = num(name, def);
  if (v < min || v > max) {
    throw InputError(command_ + ": option --" + name + ": " + formatDouble(v) +
                     " is out of range (" + formatDouble(min) + " to " + formatDouble(max) + ")");
  }
  return v;
}

long long Args::integer(const std::string& name, long long def, long long min, long long max) {
  if (!has(name)) return def;
  const long long v = integer(name, def);
  if (v < min || v > max) {
    throw InputError(command_ + ": option --" + name + ": " + std::to_string(v) +
                     " is out of range (" + std::to_string(min) + " to " + std::to_string(max) +
                     ")");
  }
  return v;
}

long long Args::integer(const std::string& name, long long def) {
  if (!has(name)) return def;
  const std::string s = str(name, "");
  const auto v = parseInteger(s);
  if (!v) throw InputError(command_ + ": option --" + name + ": '" + s + "' is not an integer");
  return *v;
}

std::vector<double> Args::nums(const std::string& name, size_t expected) {
  const std::string s = required(name);
  std::vector<double> out;
  size_t start = 0;
  while (start <= s.size()) {
    const size_t comma = s.find(',', start);
    const std::string part =
        s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto v = parseDouble(part);
    if (!v || !std::isfinite(*v)) {
      throw InputError(command_ + ": option --" + name + ": '" + part + "' is not a number");
    }
    out.push_back(*v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (expected && out.size() != expected) {
    throw InputError(command_ + ": option --" + name + " needs " + std::to_string(expected) +
                     " comma-separated numbers, got '" + s + "'");
  }
  return out;
}

std::vector<std::string> Args::list(const std::string& name, const std::string& def,
                                    const std::vector<std::string>& allowed) {
  const std::string s = str(name, def);
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= s.size()) {
    const size_t comma = s.find(',', start);
    std::string item =
        s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.empty()) {
      if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), item) == allowed.end()) {
        std::string names;
        for (const std::string& a : allowed) names += (names.empty() ? "" : ", ") + a;
        throw InputError(command_ + ": option --" + name + ": unknown '" + item + "' (one of " +
                         names + ")");
      }
      out.push_back(std::move(item));
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.empty()) throw InputError(command_ + ": option --" + name + " is an empty list");
  return out;
}

std::vector<double> Args::numList(const std::string& name, const std::string& def, double min,
                                  double max) {
  std::vector<double> out;
  for (const std::string& item : list(name, def)) {
    const auto v = parseDouble(item);
    if (!v || !std::isfinite(*v) || *v < min || *v > max) {
      throw InputError(command_ + ": option --" + name + ": '" + item + "' is not a number in [" +
                       formatDouble(min) + ", " + formatDouble(max) + "]");
    }
    out.push_back(*v);
  }
  return out;
}

void Args::finish() const {
  for (const auto& [k, used] : used_) {
    if (!used) throw InputError(command_ + ": unknown option --" + k);
  }
  if (!positional_allowed_ && !positional_.empty()) {
    throw InputError(command_ + ": unexpected argument '" + positional_.front() +
                     "' (options start with --)");
  }
}

void writeReportFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out)
    throw InputError(path, 0, std::string("cannot write the report: ") + std::strerror(errno));
  out << text;
  if (!text.empty() && text.back() != '\n') out << '\n';
  // The data may sit in the stream's buffer until close: only then does a full disk show.
  out.close();
  if (!out) {
    throw InputError(path, 0,
                     std::string("writing the report failed: ") +
                         (errno ? std::strerror(errno) : "the stream is in error"));
  }
}

}  // namespace ebba::app

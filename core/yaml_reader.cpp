#include "core/yaml_reader.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace ebba {

YamlNode::YamlNode(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

YamlNode YamlNode::loadFile(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    YAML::Node n = YAML::Load(ss.str());
    if (!n.IsDefined() || n.IsNull()) throw InputError(file, 0, "the file is empty");
    return YamlNode(n, file, "");
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML syntax: " + e.msg);
  }
}

YamlNode YamlNode::loadString(const std::string& text, const std::string& name) {
  try {
    return YamlNode(YAML::Load(text), name, "");
  } catch (const YAML::Exception& e) {
    throw InputError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML syntax: " + e.msg);
  }
}

int YamlNode::line() const {
  if (!node_.IsDefined()) return 0;
  const int l = node_.Mark().line;
  return l >= 0 ? l + 1 : 0;
}

void YamlNode::fail(const std::string& reason) const {
  const std::string where = path_.empty() ? "" : "field '" + path_ + "': ";
  throw InputError(file_, line(), where + reason);
}

bool YamlNode::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YamlNode YamlNode::operator[](const std::string& key) const {
  if (!node_.IsMap()) fail("expected a map with key '" + key + "'");
  YAML::Node child = node_[key];
  const std::string p = path_.empty() ? key : path_ + "." + key;
  if (!child.IsDefined() || child.IsNull()) {
    throw InputError(file_, line(), "missing field '" + p + "'");
  }
  return YamlNode(child, file_, p);
}

YamlNode YamlNode::at(size_t index) const {
  if (!node_.IsSequence()) fail("expected a list");
  if (index >= node_.size()) fail("list has no element " + std::to_string(index));
  return YamlNode(node_[index], file_, path_ + "[" + std::to_string(index) + "]");
}

size_t YamlNode::size() const {
  if (!node_.IsSequence() && !node_.IsMap()) fail("expected a list or a map");
  return node_.size();
}

double YamlNode::asDouble() const {
  if (!node_.IsScalar()) fail("expected a number");
  const std::string s = node_.Scalar();
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size()) fail("'" + s + "' is not a number");
    if (!std::isfinite(v)) fail("'" + s + "' is not a finite number");
    return v;
  } catch (const std::invalid_argument&) {
    fail("'" + s + "' is not a number");
  } catch (const std::out_of_range&) {
    fail("'" + s + "' is out of range");
  }
}

int YamlNode::asInt() const {
  const double v = asDouble();
  if (v != std::floor(v) || std::fabs(v) > 2e9) fail("expected an integer, got " + node_.Scalar());
  return static_cast<int>(v);
}

bool YamlNode::asBool() const {
  if (!node_.IsScalar()) fail("expected true or false");
  const std::string s = node_.Scalar();
  if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "False" || s == "no" || s == "off") return false;
  fail("expected true or false, got '" + s + "'");
}

std::string YamlNode::asString() const {
  if (!node_.IsScalar()) fail("expected a string");
  return node_.Scalar();
}

std::vector<double> YamlNode::asDoubles(size_t expected) const {
  if (!node_.IsSequence()) {
    fail(expected ? "expected a list of " + std::to_string(expected) + " numbers"
                  : "expected a list of numbers");
  }
  if (expected && node_.size() != expected) {
    fail("expected " + std::to_string(expected) + " numbers, got " + std::to_string(node_.size()));
  }
  std::vector<double> v;
  v.reserve(node_.size());
  for (size_t i = 0; i < node_.size(); ++i) v.push_back(at(i).asDouble());
  return v;
}

double YamlNode::get(const std::string& key, double def) const {
  return has(key) ? (*this)[key].asDouble() : def;
}
int YamlNode::get(const std::string& key, int def) const {
  return has(key) ? (*this)[key].asInt() : def;
}
bool YamlNode::get(const std::string& key, bool def) const {
  return has(key) ? (*this)[key].asBool() : def;
}
std::string YamlNode::get(const std::string& key, const std::string& def) const {
  return has(key) ? (*this)[key].asString() : def;
}

std::vector<std::string> YamlNode::keys() const {
  std::vector<std::string> k;
  if (!node_.IsMap()) return k;
  for (const auto& kv : node_) k.push_back(kv.first.as<std::string>());
  return k;
}

void YamlNode::requireKnownKeys(std::initializer_list<const char*> allowed) const {
  requireKnownKeys(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void YamlNode::requireKnownKeys(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) fail("expected a map");
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      const int l = kv.first.Mark().line;
      const std::string p = path_.empty() ? k : path_ + "." + k;
      throw InputError(file_, l >= 0 ? l + 1 : line(),
                       "unknown field '" + p + "' (known: " + list + ")");
    }
  }
}

}  // namespace ebba

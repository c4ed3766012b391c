// YamlReader: strict, file-aware access to YAML documents. Every lookup names the file, the
// line and the field path on failure, and unknown keys are reported, so a typo in a robot,
// track or library file is an error instead of a silently ignored value.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <initializer_list>
#include <string>
#include <vector>

#include "core/input_error.h"

namespace ebba {

class YamlNode {
 public:
  YamlNode(YAML::Node node, std::string file, std::string path);

  // Load a whole file; throws InputError for a missing file or a syntax error (with line).
  static YamlNode loadFile(const std::string& file);
  // Parse text (for tests and embedded documents); `name` is used in messages.
  static YamlNode loadString(const std::string& text, const std::string& name);

  bool has(const std::string& key) const;
  YamlNode operator[](const std::string& key) const;  // required child
  YamlNode at(size_t index) const;                    // required sequence element
  size_t size() const;
  bool isMap() const { return node_.IsMap(); }
  bool isSequence() const { return node_.IsSequence(); }
  bool isScalar() const { return node_.IsScalar(); }

  double asDouble() const;
  int asInt() const;
  bool asBool() const;
  std::string asString() const;
  std::vector<double> asDoubles(size_t expected = 0) const;  // 0: any length
  template <size_t N>
  std::array<double, N> asArray() const {
    auto v = asDoubles(N);
    std::array<double, N> a{};
    for (size_t i = 0; i < N; ++i) a[i] = v[i];
    return a;
  }

  // Optional lookups with defaults.
  double get(const std::string& key, double def) const;
  int get(const std::string& key, int def) const;
  bool get(const std::string& key, bool def) const;
  std::string get(const std::string& key, const std::string& def) const;
  std::string get(const std::string& key, const char* def) const {
    return get(key, std::string(def));
  }

  // Keys of a map, in document order.
  std::vector<std::string> keys() const;
  // Throws if the map has a key outside `allowed`.
  void requireKnownKeys(std::initializer_list<const char*> allowed) const;
  void requireKnownKeys(const std::vector<std::string>& allowed) const;

  [[noreturn]] void fail(const std::string& reason) const;
  int line() const;  // 1-based, 0 if unknown
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const YAML::Node& raw() const { return node_; }

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

}  // namespace ebba

#include "core/yaml_reader.h"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/number_text.h"
#include "core/text.h"

namespace ebba {
namespace {

// A YAML file larger than this is refused before parsing: EBBA's YAML files are a few kB.
constexpr std::streamoff kMaxYamlBytes = 16 << 20;
// Budget of nodes visited by the duplicate-key check (aliases may share subtrees, so the walk
// is bounded instead of trusting the document's shape).
constexpr long kMaxYamlNodeVisits = 1000000;

int lineOf(const YAML::Mark& m) {
  return m.line >= 0 ? m.line + 1 : 0;
}

// A map key as text; a list or a map used as a key (`[a, b]: 1`) is no field name (as<string>
// would throw YAML::BadConversion, which is no InputError; found by fuzzing).
std::string keyText(const YAML::Node& key, const std::string& file, const std::string& path) {
  if (!key.IsScalar()) {
    throw InputError(file, lineOf(key.Mark()),
                     (path.empty() ? std::string() : "field '" + path + "': ") +
                         "a map key must be a name, not a list or a map");
  }
  return key.Scalar();
}

// yaml-cpp keeps both entries of a repeated key and node[key] returns the first: the second
// value would be dropped without a word. Refuse it, naming the line of the repeat.
void checkDuplicateKeys(const YAML::Node& n, const std::string& name, const std::string& path,
                        long& budget, int depth) {
  if (--budget < 0) throw InputError(name, 0, "the document has too many nodes");
  if (depth > 200) throw InputError(name, lineOf(n.Mark()), "the document nests too deeply");
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : std::string("<complex key>");
      const std::string p = path.empty() ? k : path + "." + k;
      if (!seen.insert(k).second) {
        throw InputError(name, lineOf(kv.first.Mark()),
                         "field '" + p + "' is given twice (the second value would be ignored)");
      }
      checkDuplicateKeys(kv.second, name, p, budget, depth + 1);
    }
  } else if (n.IsSequence()) {
    size_t i = 0;
    for (const auto& e : n) {
      checkDuplicateKeys(e, name, path + "[" + std::to_string(i++) + "]", budget, depth + 1);
    }
  }
}

// Counts the documents of a text (stops at the second): only the document boundaries matter.
struct DocumentCounter : YAML::EventHandler {
  int documents = 0;
  YAML::Mark second;
  void OnDocumentStart(const YAML::Mark& m) override {
    if (++documents == 2) second = m;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// The one parser entry: the whole text must be exactly one YAML document. yaml-cpp's Load reads
// the first document and silently drops the rest, and a line dedented below the first line's
// indentation (or a '---') starts a new document: a file's tail would be ignored. The documents
// are counted by a parser that stops at the second one: yaml-cpp's LoadAll never ends on a text
// that starts with ',' (it yields empty documents forever; found by fuzzing).
YAML::Node parseOne(const std::string& text, const std::string& name, bool allowEmpty) {
  std::vector<YAML::Node> docs;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentCounter counter;
    while (counter.documents < 2 && parser.HandleNextDocument(counter)) {
    }
    if (counter.documents > 1) {
      throw InputError(name, lineOf(counter.second),
                       "the file goes on after its YAML document ends here (a line indented less "
                       "than the first line, or a '---' / '...' document marker); one document "
                       "per file");
    }
    if (counter.documents == 1) docs.push_back(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    throw InputError(name, lineOf(e.mark), "YAML syntax: " + e.msg);
  }
  if (docs.empty() || !docs[0].IsDefined() || docs[0].IsNull()) {
    if (allowEmpty) return YAML::Node();
    throw InputError(name, 0, "the file is empty");
  }
  long budget = kMaxYamlNodeVisits;
  checkDuplicateKeys(docs[0], name, "", budget, 0);
  return docs[0];
}

}  // namespace

YamlNode::YamlNode(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

YamlNode YamlNode::loadFile(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "cannot open file");
  in.seekg(0, std::ios::end);
  const std::streamoff bytes = in.tellg();
  if (bytes > kMaxYamlBytes) {
    throw InputError(file, 0,
                     "the file has " + std::to_string(bytes) +
                         " bytes, more than a YAML file of "
                         "EBBA may have (" +
                         std::to_string(kMaxYamlBytes) + ")");
  }
  in.seekg(0, std::ios::beg);
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(file, 0, "cannot read file");
  return YamlNode(parseOne(ss.str(), file, false), file, "");
}

YamlNode YamlNode::loadString(const std::string& text, const std::string& name) {
  return YamlNode(parseOne(text, name, true), name, "");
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
  // Locale-independent: under LANG=de_DE the C locale's strtod would stop at the '.'.
  const auto v = parseDouble(s);
  if (!v) fail("'" + s + "' is not a number");
  if (!std::isfinite(*v)) fail("'" + s + "' is not a finite number");
  return *v;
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
  for (const auto& kv : node_) k.push_back(keyText(kv.first, file_, path_));
  return k;
}

void YamlNode::requireKnownKeys(std::initializer_list<const char*> allowed) const {
  requireKnownKeys(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void YamlNode::requireKnownKeys(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) fail("expected a map");
  for (const auto& kv : node_) {
    const std::string k = keyText(kv.first, file_, path_);
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      const int l = kv.first.Mark().line;
      const std::string p = path_.empty() ? k : path_ + "." + k;
      throw InputError(file_, l >= 0 ? l + 1 : line(),
                       "unknown field '" + p + "' (known: " + joinText(allowed) + ")");
    }
  }
}

}  // namespace ebba

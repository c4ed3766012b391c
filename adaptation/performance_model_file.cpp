// Save and load of PerformanceModel (declared in performance_model.h). The file is a short text
// header, then the library configuration YAML, then SOGPR's versioned binary file verbatim:
//   EBBA-PERFORMANCE-MODEL
//   version 2
//   robot quadruped
//   inputs step_length_z,turn_rate,...,slope_x,slope_y,obstacle_height,roughness
//   outputs velocity_x,velocity_y,...,vibration
//   options ard=0 optimize_hyper=1 hyper_min_samples=20 hyper_optimized=1
//   config <bytes>\n<LibraryConfig::toYaml()>
//   sogpr <bytes>\n<Sogpr::save() file>
//   checksum crc64 <16 hex digits: CRC-64 of every byte before this line>
// Loading reads the whole file (at most kMaxModelBytes), verifies the checksum first, and bounds
// every byte count by what is left of the file, so no length field can make it allocate more.
// The layout lines are checked against the stored configuration and this build's feature
// names, so a model of another robot or feature layout is refused with a clear message.
#include <fstream>
#include <sstream>

#include "adaptation/performance_model.h"
#include "core/checksum.h"
#include "core/input_error.h"
#include "core/number_text.h"
#include "core/text.h"

namespace ebba::adaptation {

namespace {

constexpr const char* kMagic = "EBBA-PERFORMANCE-MODEL";
constexpr int kVersion = 2;  // 2: checksum line
constexpr std::streamoff kMaxModelBytes = std::streamoff(1) << 31;
constexpr const char* kChecksumKey = "checksum crc64 ";

std::vector<std::string> outputNames() {
  std::vector<std::string> n;
  for (const auto& p : performanceInfo()) n.emplace_back(p.name);
  return n;
}

class HeaderReader {
 public:
  HeaderReader(std::istream& in, const std::string& path) : in_(in), path_(path) {}
  // The value after "key " on the next line.
  std::string line(const std::string& key) {
    std::string l;
    ++line_;
    if (!std::getline(in_, l)) fail("truncated file: missing '" + key + "' line");
    if (l.compare(0, key.size() + 1, key + " ") != 0)
      fail("expected '" + key + " ...', found '" + l.substr(0, 60) + "'");
    return l.substr(key.size() + 1);
  }
  std::string block(const std::string& key) {
    const std::string n = line(key);
    const auto parsed = parseUnsigned(n);
    if (!parsed) fail("bad byte count '" + n + "' of " + key);
    // Bounded by what is left of the file: a length field cannot make us allocate more.
    const std::streamoff here = in_.tellg();
    in_.seekg(0, std::ios::end);
    const std::streamoff left = in_.tellg() - here;
    in_.seekg(here);
    if (*parsed > static_cast<unsigned long long>(left)) {
      fail("truncated file: the " + key + " block says " + n + " bytes, the file has " +
           std::to_string(left) + " left");
    }
    const std::size_t bytes = static_cast<std::size_t>(*parsed);
    std::string s(bytes, '\0');
    in_.read(s.data(), static_cast<std::streamsize>(bytes));
    if (!in_) fail("truncated file: the " + key + " block ends early");
    if (in_.get() != '\n') fail("corrupt file: no line end after the " + key + " block");
    ++line_;
    return s;
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(path_, line_, "performance model: " + why);
  }

 private:
  std::istream& in_;
  const std::string& path_;
  int line_ = 0;
};

}  // namespace

void PerformanceModel::save(const std::string& path) const {
  const std::string gp_bytes = gp_.toBytes();
  const std::string yaml = config_.toYaml();
  std::ostringstream out(std::ios::binary);
  out << kMagic << "\n"
      << "version " << kVersion << "\n"
      << "robot " << config_.robot << "\n"
      << "inputs " << joinText(inputNames(), ",") << "\n"
      << "outputs " << joinText(outputNames(), ",") << "\n"
      << "options ard=" << (opt_.ard ? 1 : 0) << " optimize_hyper=" << (opt_.optimize_hyper ? 1 : 0)
      << " hyper_min_samples=" << opt_.hyper_min_samples
      << " hyper_optimized=" << (hyper_done_ ? 1 : 0) << "\n"
      << "config " << yaml.size() << "\n"
      << yaml << "\n"
      << "sogpr " << gp_bytes.size() << "\n";
  out.write(gp_bytes.data(), static_cast<std::streamsize>(gp_bytes.size()));
  out << "\n";
  std::string bytes = out.str();
  bytes += kChecksumKey + crc64Hex(crc64(bytes)) + "\n";
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw InputError(path, 0, "cannot open for writing");
  file.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  file.close();
  if (!file) throw InputError(path, 0, "write failed");
}

PerformanceModel PerformanceModel::load(const std::string& path,
                                        const std::string& expected_robot) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path, 0, "cannot open performance model file");
  file.seekg(0, std::ios::end);
  const std::streamoff size = file.tellg();
  if (size < 0 || size > kMaxModelBytes) {
    throw InputError(path, 0, "performance model: the file is larger than 2 GiB");
  }
  file.seekg(0, std::ios::beg);
  std::string all(static_cast<std::size_t>(size), '\0');
  file.read(all.data(), size);
  if (!file) throw InputError(path, 0, "cannot read performance model file");
  {
    // Magic and version first: a foreign or an older file gets the message that helps.
    std::istringstream pre(all.substr(0, 256));
    HeaderReader h(pre, path);
    std::string magic;
    std::getline(pre, magic);
    if (magic != kMagic) {
      h.fail(
          "not an EBBA performance model file (use `ebba model train` to make one; a bare "
          "SOGPR file is not enough)");
    }
    const std::string version = h.line("version");
    if (version != std::to_string(kVersion)) {
      h.fail("file version " + version + ", this build reads version " + std::to_string(kVersion) +
             " (train the model again with `ebba model train`)");
    }
  }
  // The checksum line ends the file; it covers every byte before it.
  const std::size_t key_len = std::char_traits<char>::length(kChecksumKey);
  const std::size_t tail = key_len + 16 + 1;
  const std::size_t body = all.size() >= tail ? all.size() - tail : 0;
  if (all.size() < tail || all.compare(body, key_len, kChecksumKey) != 0 || all.back() != '\n') {
    throw InputError(path, 0, "performance model: truncated file (no checksum line at its end)");
  }
  const auto stored = parseCrc64Hex(std::string_view(all).substr(body + key_len, 16));
  if (!stored || *stored != crc64(std::string_view(all).substr(0, body))) {
    throw InputError(path, 0,
                     "performance model: checksum mismatch (the file was changed or damaged "
                     "after it was written)");
  }
  all.resize(body);
  std::istringstream in(all, std::ios::binary);
  HeaderReader h(in, path);
  std::string magic;
  std::getline(in, magic);
  h.line("version");
  const std::string robot = h.line("robot");
  if (!expected_robot.empty() && robot != expected_robot) {
    h.fail("the model is of robot '" + robot + "', expected '" + expected_robot + "'");
  }
  const std::string inputs = h.line("inputs");
  const std::string outputs = h.line("outputs");
  if (outputs != joinText(outputNames(), ",")) {
    h.fail("the model's performance features (" + outputs + ") are not this build's (" +
           joinText(outputNames(), ",") + ")");
  }
  std::istringstream options(h.line("options"));
  PerformanceModelOptions opt;
  bool hyper_done = false;
  for (std::string kv; options >> kv;) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) h.fail("bad option '" + kv + "'");
    const std::string k = kv.substr(0, eq);
    const auto parsed = parseInteger(kv.substr(eq + 1));
    if (!parsed || *parsed < 0 || *parsed > 1000000000) h.fail("bad option value '" + kv + "'");
    const int v = static_cast<int>(*parsed);
    if (k == "ard")
      opt.ard = v != 0;
    else if (k == "optimize_hyper")
      opt.optimize_hyper = v != 0;
    else if (k == "hyper_min_samples")
      opt.hyper_min_samples = v;
    else if (k == "hyper_optimized")
      hyper_done = v != 0;
    else
      h.fail("unknown option '" + k + "'");
  }
  const std::string yaml = h.block("config");
  LibraryConfig config;
  try {
    config = LibraryConfig::fromYaml(
        YamlNode::loadString(yaml, path + " (embedded library configuration)"), nullptr);
  } catch (const InputError& e) {
    h.fail(std::string("embedded library configuration: ") + e.what());
  }
  if (config.robot != robot) h.fail("header robot '" + robot + "' != configuration robot");
  const std::string gp_bytes = h.block("sogpr");

  Sogpr gp = [&] {
    try {
      return Sogpr::fromBytes(gp_bytes, path);
    } catch (const InputError& e) {
      h.fail(std::string("embedded SOGPR model: ") + e.reason());
    }
  }();
  opt.sogpr = gp.options();
  opt.hyper = gp.hyperparameters();
  PerformanceModel m(config, opt, std::move(gp), hyper_done);
  if (inputs != joinText(m.inputNames(), ",")) {
    h.fail("the model's inputs (" + inputs + ") do not match its configuration (" +
           joinText(m.inputNames(), ",") + ")");
  }
  if (m.gp_.inputDim() != m.inputDim() || m.gp_.outputDim() != kPerformanceSize) {
    h.fail("the SOGPR model has " + std::to_string(m.gp_.inputDim()) + " inputs and " +
           std::to_string(m.gp_.outputDim()) + " outputs, the layout " +
           std::to_string(m.inputDim()) + " and " + std::to_string(kPerformanceSize));
  }
  return m;
}

}  // namespace ebba::adaptation

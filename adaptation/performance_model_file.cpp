// Save and load of PerformanceModel (declared in performance_model.h). The file is a short text
// header, then the library configuration YAML, then SOGPR's versioned binary file verbatim:
//   EBBA-PERFORMANCE-MODEL
//   version 1
//   robot quadruped
//   inputs step_length_z,turn_rate,...,slope_x,slope_y,obstacle_height,roughness
//   outputs velocity_x,velocity_y,...,vibration
//   options ard=0 optimize_hyper=1 hyper_min_samples=20 hyper_optimized=1
//   config <bytes>\n<LibraryConfig::toYaml()>
//   sogpr <bytes>\n<Sogpr::save() file>
// The layout lines are checked against the stored configuration and this build's feature
// names, so a model of another robot or feature layout is refused with a clear message.
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <unistd.h>

#include "adaptation/performance_model.h"
#include "core/input_error.h"

namespace ebba::adaptation {

namespace {

constexpr const char* kMagic = "EBBA-PERFORMANCE-MODEL";
constexpr int kVersion = 1;

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

std::vector<std::string> outputNames() {
  std::vector<std::string> n;
  for (const auto& p : performanceInfo()) n.emplace_back(p.name);
  return n;
}

// A temporary file path for SOGPR's own save/load (removed by the destructor).
class TempFile {
 public:
  TempFile() {
    static std::atomic<int> counter{0};
    path_ = (std::filesystem::temp_directory_path() / ("ebba_pmodel_" + std::to_string(::getpid()) +
                                                       "_" + std::to_string(counter++) + ".sogpr"))
                .string();
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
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
    std::size_t bytes = 0;
    try {
      bytes = std::stoull(n);
    } catch (const std::exception&) {
      fail("bad byte count '" + n + "' of " + key);
    }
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
  TempFile tmp;
  gp_.save(tmp.path());
  const std::string gp_bytes = readAll(tmp.path());
  const std::string yaml = config_.toYaml();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path, 0, "cannot open for writing");
  out << kMagic << "\n"
      << "version " << kVersion << "\n"
      << "robot " << config_.robot << "\n"
      << "inputs " << join(inputNames()) << "\n"
      << "outputs " << join(outputNames()) << "\n"
      << "options ard=" << (opt_.ard ? 1 : 0) << " optimize_hyper=" << (opt_.optimize_hyper ? 1 : 0)
      << " hyper_min_samples=" << opt_.hyper_min_samples
      << " hyper_optimized=" << (hyper_done_ ? 1 : 0) << "\n"
      << "config " << yaml.size() << "\n"
      << yaml << "\n"
      << "sogpr " << gp_bytes.size() << "\n";
  out.write(gp_bytes.data(), static_cast<std::streamsize>(gp_bytes.size()));
  out << "\n";
  if (!out) throw InputError(path, 0, "write failed");
}

PerformanceModel PerformanceModel::load(const std::string& path,
                                        const std::string& expected_robot) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open performance model file");
  HeaderReader h(in, path);
  std::string magic;
  std::getline(in, magic);
  if (magic != kMagic) {
    h.fail(
        "not an EBBA performance model file (use `ebba model train` to make one; a bare "
        "SOGPR file is not enough)");
  }
  const std::string version = h.line("version");
  if (version != std::to_string(kVersion)) {
    h.fail("file version " + version + ", this build reads version " + std::to_string(kVersion));
  }
  const std::string robot = h.line("robot");
  if (!expected_robot.empty() && robot != expected_robot) {
    h.fail("the model is of robot '" + robot + "', expected '" + expected_robot + "'");
  }
  const std::string inputs = h.line("inputs");
  const std::string outputs = h.line("outputs");
  if (outputs != join(outputNames())) {
    h.fail("the model's performance features (" + outputs + ") are not this build's (" +
           join(outputNames()) + ")");
  }
  std::istringstream options(h.line("options"));
  PerformanceModelOptions opt;
  bool hyper_done = false;
  for (std::string kv; options >> kv;) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) h.fail("bad option '" + kv + "'");
    const std::string k = kv.substr(0, eq);
    int v = 0;
    try {
      v = std::stoi(kv.substr(eq + 1));
    } catch (const std::exception&) {
      h.fail("bad option value '" + kv + "'");
    }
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

  TempFile tmp;
  {
    std::ofstream out(tmp.path(), std::ios::binary | std::ios::trunc);
    out.write(gp_bytes.data(), static_cast<std::streamsize>(gp_bytes.size()));
    if (!out) throw InputError(tmp.path(), 0, "cannot write temporary SOGPR file");
  }
  Sogpr gp = [&] {
    try {
      return Sogpr::load(tmp.path());
    } catch (const InputError& e) {
      h.fail(std::string("embedded SOGPR model: ") + e.reason());
    }
  }();
  opt.sogpr = gp.options();
  opt.hyper = gp.hyperparameters();
  PerformanceModel m(config, opt, std::move(gp), hyper_done);
  if (inputs != join(m.inputNames())) {
    h.fail("the model's inputs (" + inputs + ") do not match its configuration (" +
           join(m.inputNames()) + ")");
  }
  if (m.gp_.inputDim() != m.inputDim() || m.gp_.outputDim() != kPerformanceSize) {
    h.fail("the SOGPR model has " + std::to_string(m.gp_.inputDim()) + " inputs and " +
           std::to_string(m.gp_.outputDim()) + " outputs, the layout " +
           std::to_string(m.inputDim()) + " and " + std::to_string(kPerformanceSize));
  }
  return m;
}

}  // namespace ebba::adaptation

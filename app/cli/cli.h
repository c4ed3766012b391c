// The command registry of the headless CLI `ebba`: every command lives in its own cmd_*.cpp
// and registers itself with EBBA_COMMAND, so adding a command touches no other file.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ebba::app {

using CommandFn = std::function<int(const std::vector<std::string>& args)>;

struct CommandInfo {
  std::string name;
  std::string summary;  // one line for `ebba help`
  std::string usage;    // full usage text for `ebba help NAME` and on bad arguments
  CommandFn run;
};

std::map<std::string, CommandInfo>& commandRegistry();

struct CommandRegistrar {
  CommandRegistrar(const std::string& name, const std::string& summary, const std::string& usage,
                   CommandFn fn);
};

// `ebba bench NAME`: benchmarks register like commands.
std::map<std::string, CommandInfo>& benchRegistry();
struct BenchRegistrar {
  BenchRegistrar(const std::string& name, const std::string& summary, CommandFn fn);
};

// Writes `j` (indented) to `path`; InputError naming the file if it cannot be written in full
// (checked after closing, so a full disk or /dev/full is an error, not a silent loss).
void writeReportFile(const std::string& path, const nlohmann::json& j);

// The option every command shares: `--package-path DIR[:DIR...]` (repeatable) names the folders
// where package:// URIs of URDF meshes are found, before $ROS_PACKAGE_PATH. Removes the
// options from args and returns the folders in order; throws InputError for a missing value.
std::vector<std::string> takePackagePath(std::vector<std::string>& args);

// Simple argument access for commands: --key value, --flag; throws InputError naming the option.
class Args {
 public:
  Args(const std::vector<std::string>& args, const std::string& command);
  bool flag(const std::string& name);  // --name present (consumed)
  bool has(const std::string& name) const;
  std::string str(const std::string& name, const std::string& def);
  std::string required(const std::string& name);
  // --name on|off; anything else is an InputError naming the option and the value.
  bool onOff(const std::string& name, bool def);
  double num(const std::string& name, double def);
  long long integer(const std::string& name, long long def);
  // Range-checked: a value outside [min, max] is an InputError naming the option and the range
  // (the default is not checked: it is the program's own).
  double num(const std::string& name, double def, double min, double max);
  long long integer(const std::string& name, long long def, long long min, long long max);
  std::vector<double> nums(const std::string& name, size_t expected);  // "a,b,c"
  // "a,b,c" with the default `def` when absent; empty items are skipped, an empty list is an
  // InputError. `allowed`, when not empty, is the closed set the items must come from.
  std::vector<std::string> list(const std::string& name, const std::string& def,
                                const std::vector<std::string>& allowed = {});
  // "1,2.5,4" (default `def` when absent), every item a number in [min, max].
  std::vector<double> numList(const std::string& name, const std::string& def, double min,
                              double max);
  std::vector<std::string> positional() const { return positional_; }
  // The command takes positional arguments (kb merge's FROM libraries): finish() lets them be.
  void allowPositional() { positional_allowed_ = true; }
  // Call after reading every option: any option not consumed is an error, and so is a positional
  // argument unless allowed (a value without its option, or a flag given a value, would
  // otherwise be ignored without a word).
  void finish() const;

 private:
  std::string command_;
  std::map<std::string, std::string> values_;
  std::map<std::string, bool> used_;
  std::vector<std::string> positional_;
  bool positional_allowed_ = false;
};

// Writes a report (JSON text) to `path` and checks the stream after closing it, so a full disk
// or /dev/full is an InputError naming the file instead of a report that silently is not there.
void writeReportFile(const std::string& path, const std::string& text);

}  // namespace ebba::app

#define EBBA_CAT2(a, b) a##b
#define EBBA_CAT(a, b) EBBA_CAT2(a, b)
#define EBBA_COMMAND(name, summary, usage, fn) \
  static ::ebba::app::CommandRegistrar EBBA_CAT(ebba_cmd_, __LINE__)(name, summary, usage, fn)
#define EBBA_BENCH(name, summary, fn) \
  static ::ebba::app::BenchRegistrar EBBA_CAT(ebba_bench_, __LINE__)(name, summary, fn)

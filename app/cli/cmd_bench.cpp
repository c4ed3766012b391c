// ebba bench NAME: the project's speed measurements, each printing its baseline and ratio.
#include <iostream>

#include "app/cli/cli.h"
#include "core/input_error.h"

namespace ebba::app {
namespace {

std::string benchList() {
  std::string s;
  for (const auto& [name, info] : benchRegistry()) s += "  " + name + "  " + info.summary + "\n";
  return s;
}

int cmdBench(const std::vector<std::string>& argv) {
  if (argv.empty()) {
    std::cout << "usage: ebba bench NAME [OPTIONS]\n\nbenchmarks:\n" << benchList();
    return 2;
  }
  auto it = benchRegistry().find(argv[0]);
  if (it == benchRegistry().end()) {
    throw InputError("bench: unknown benchmark '" + argv[0] + "'; known:\n" + benchList());
  }
  return it->second.run(std::vector<std::string>(argv.begin() + 1, argv.end()));
}

}  // namespace

EBBA_COMMAND("bench", "speed benchmarks (sim, ...) with baselines and ratios",
             "ebba bench NAME [OPTIONS]   (ebba bench: list the benchmarks)", cmdBench);

}  // namespace ebba::app

// ebba: the headless command-line interface. Never creates a window; needs no display.
#include <cstdio>
#include <exception>
#include <iostream>

#include "app/cli/cli.h"
#include "core/input_error.h"
#include "core/resources.h"

namespace {

void printHelp() {
  std::cout << "usage: ebba COMMAND [OPTIONS]\n\ncommands:\n";
  for (const auto& [name, info] : ebba::app::commandRegistry()) {
    std::printf("  %-10s %s\n", name.c_str(), info.summary.c_str());
  }
  std::cout << "\n`ebba help COMMAND` shows a command's options. Every command also takes\n"
               "--package-path DIR[:DIR...]: where package:// URIs of URDF meshes are found\n"
               "(before $ROS_PACKAGE_PATH).\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  auto& registry = ebba::app::commandRegistry();
  if (args.empty() || args[0] == "help" || args[0] == "--help" || args[0] == "-h") {
    if (args.size() >= 2 && registry.count(args[1])) {
      std::cout << registry[args[1]].usage << "\n";
      return 0;
    }
    printHelp();
    return args.empty() ? 2 : 0;
  }
  auto it = registry.find(args[0]);
  if (it == registry.end()) {
    std::cerr << "ebba: unknown command '" << args[0] << "'\n";
    printHelp();
    return 2;
  }
  std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    ebba::setRobotPackagePath(ebba::app::takePackagePath(rest));
  } catch (const ebba::InputError& e) {
    std::cerr << "ebba " << args[0] << ": error: " << e.what() << "\n";
    return 2;
  }
  for (const auto& a : rest) {
    if (a == "--help" || a == "-h") {
      std::cout << it->second.usage << "\n";
      return 0;
    }
  }
  try {
    return it->second.run(rest);
  } catch (const ebba::InputError& e) {
    std::cerr << "ebba " << args[0] << ": error: " << e.what() << "\n";
    std::cerr << "usage: " << it->second.usage << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ebba " << args[0] << ": error: " << e.what() << "\n";
    return 1;
  }
}

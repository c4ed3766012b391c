// Runs the `ebba` executable under test (EBBA_CLI) and collects its exit status and output:
// the one helper of the CLI test files.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

struct CliResult {
  int status = -1;
  std::string out;  // stdout, and stderr unless discarded
};

inline CliResult runCli(const std::string& args, bool with_stderr = true) {
  const std::string cmd =
      std::string(EBBA_CLI) + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

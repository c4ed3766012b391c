// The libFuzzer driver (clang -fsanitize=fuzzer): ./ebba.sh fuzz TARGET runs it with
// EBBA_FUZZ_TARGET=TARGET. Built only with -DEBBA_FUZZ=ON.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "test/fuzz/fuzz_targets.h"

namespace {
const ebba::fuzz::TargetInfo* g_target = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* name = std::getenv("EBBA_FUZZ_TARGET");
  g_target = name ? ebba::fuzz::findTarget(name) : nullptr;
  if (!g_target) {
    std::fprintf(stderr, "ebba_fuzz: set EBBA_FUZZ_TARGET to one of:");
    for (const auto& t : ebba::fuzz::targets()) std::fprintf(stderr, " %s", t.name);
    std::fprintf(stderr, "\n");
    std::exit(2);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ebba::fuzz::runOne(*g_target, data, size);
  return 0;
}

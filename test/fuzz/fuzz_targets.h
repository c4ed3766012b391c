// Fuzz entry points, one per parser of user files: plain functions, so the libFuzzer driver
// (fuzz_main.cpp, clang only) and the corpus replay test (test_fuzz_replay.cpp, any compiler)
// run the very same code. Each feeds the bytes to the parser as a user's file and returns
// normally when the parser accepted them or refused them with an InputError; anything else (a
// different exception, a crash, a sanitizer report) is a bug.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ebba::fuzz {

using Target = void (*)(const std::uint8_t* data, std::size_t size);

struct TargetInfo {
  const char* name;
  Target run;
  const char* what;  // the parser it feeds
};

// Every target: robot_yaml, track, behavior_preset, controller_file, record_schedule,
// velocity_profile,
// generation_grid, generation_scenarios, experiences_csv, sogpr_model, performance_model,
// library_open.
const std::vector<TargetInfo>& targets();
const TargetInfo* findTarget(const std::string& name);

// Runs one input through a target. InputErrors are the parser's answer to bad input and are
// swallowed; every other exception propagates (libFuzzer reports it as a crash).
void runOne(const TargetInfo& t, const std::uint8_t* data, std::size_t size);

}  // namespace ebba::fuzz

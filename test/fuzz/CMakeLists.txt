# Fuzz targets for every parser of user files (fuzz_targets.cpp). The corpus replay test builds
# with any compiler; the libFuzzer driver ebba_fuzz only with clang and -DEBBA_FUZZ=ON
# (./ebba.sh fuzz configures that build in build-asan).
add_library(ebba_fuzz_targets STATIC fuzz_targets.cpp)
target_link_libraries(ebba_fuzz_targets PUBLIC ebba_generation ebba_station)

add_executable(test_fuzz_replay test_fuzz_replay.cpp)
target_link_libraries(test_fuzz_replay PRIVATE ebba_fuzz_targets GTest::gtest_main)
target_compile_definitions(test_fuzz_replay PRIVATE
  EBBA_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
gtest_discover_tests(test_fuzz_replay DISCOVERY_TIMEOUT 60)

if(EBBA_FUZZ)
  add_executable(ebba_fuzz fuzz_main.cpp)
  target_link_libraries(ebba_fuzz PRIVATE ebba_fuzz_targets)
  target_link_options(ebba_fuzz PRIVATE -fsanitize=fuzzer)
endif()

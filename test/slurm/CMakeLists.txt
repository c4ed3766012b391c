# The Slurm test (label "slurm"): a single-node cluster started in a temporary directory runs a
# `kb generate --slurm` job array. Needs root and Debian's munge and Slurm daemons.
add_executable(test_slurm test_slurm_cluster.cpp)
target_link_libraries(test_slurm PRIVATE ebba_adaptation GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(test_slurm PRIVATE ${CMAKE_SOURCE_DIR}/test/app)
target_compile_definitions(test_slurm PRIVATE
  EBBA_CLI="$<TARGET_FILE:ebba>"
  EBBA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_slurm ebba)
gtest_discover_tests(test_slurm DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slurm TIMEOUT 900)

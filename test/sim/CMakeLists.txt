add_executable(test_sim
  test_world.cpp
)
target_link_libraries(test_sim PRIVATE ebba_sim GTest::gtest_main)
target_compile_definitions(test_sim PRIVATE EBBA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(test_sim DISCOVERY_TIMEOUT 60)

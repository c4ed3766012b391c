file(GLOB EBBA_TEST_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_control ${EBBA_TEST_CONTROL_SOURCES})
target_link_libraries(test_control PRIVATE ebba_control GTest::gtest_main)
target_compile_definitions(test_control PRIVATE EBBA_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/test/sim/data"
  EBBA_RESOURCE_DIR="${EBBA_RESOURCE_DIR}")
gtest_discover_tests(test_control DISCOVERY_TIMEOUT 60)

file(GLOB EBBA_TEST_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_control ${EBBA_TEST_CONTROL_SOURCES})
target_link_libraries(test_control PRIVATE ebba_control GTest::gtest_main)
gtest_discover_tests(test_control DISCOVERY_TIMEOUT 60)

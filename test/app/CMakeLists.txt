file(GLOB EBBA_TEST_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_app ${EBBA_TEST_APP_SOURCES})
target_link_libraries(test_app PRIVATE ebba_generation ebba_station GTest::gtest_main)
target_compile_definitions(test_app PRIVATE
  EBBA_CLI="$<TARGET_FILE:ebba>"
  EBBA_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/test/sim/data")
add_dependencies(test_app ebba)
gtest_discover_tests(test_app DISCOVERY_TIMEOUT 60)

# GUI tests: the real station window under a display (./ebba.sh test runs them in xvfb-run).
file(GLOB EBBA_TEST_GUI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_gui ${EBBA_TEST_GUI_SOURCES})
set_target_properties(test_gui PROPERTIES AUTOMOC ON)
target_link_libraries(test_gui PRIVATE ebba_gui Qt5::Test GTest::gtest)
target_compile_definitions(test_gui PRIVATE EBBA_STATION="$<TARGET_FILE:ebba-station>"
  EBBA_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/test/sim/data")
add_dependencies(test_gui ebba-station)
gtest_discover_tests(test_gui DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui)

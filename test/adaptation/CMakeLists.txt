file(GLOB EBBA_TEST_ADAPTATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(EBBA_TEST_ADAPTATION_SOURCES)
  add_executable(test_adaptation ${EBBA_TEST_ADAPTATION_SOURCES})
  target_link_libraries(test_adaptation PRIVATE ebba_adaptation GTest::gtest_main)
  target_compile_definitions(test_adaptation PRIVATE
    EBBA_SHARED_DATA_DIR="${EBBA_SHARED_DIR}/data"
    EBBA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    EBBA_FUZZ_CORPUS_DIR="${CMAKE_SOURCE_DIR}/test/fuzz/corpus")
  gtest_discover_tests(test_adaptation DISCOVERY_TIMEOUT 60)
endif()

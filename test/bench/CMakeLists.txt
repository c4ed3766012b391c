# Google Benchmark executables (not part of ctest): build/test/bench/bench_*.
file(GLOB EBBA_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${EBBA_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ebba_generation ebba_station benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE EBBA_SHARED_DATA_DIR="${EBBA_SHARED_DIR}/data")
endforeach()

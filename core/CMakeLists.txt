# core: what every layer shares and nothing else: input errors, strict YAML access,
# resource lookup. (DESIGN.md lists five layers; `control/` must not see `sim/`, so the
# few shared utilities live here instead of in either.)
add_library(ebba_core STATIC input_error.cpp yaml_reader.cpp resources.cpp)
target_include_directories(ebba_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ebba_core PUBLIC yaml-cpp)
target_compile_definitions(ebba_core PRIVATE EBBA_RESOURCE_DIR="${EBBA_RESOURCE_DIR}")

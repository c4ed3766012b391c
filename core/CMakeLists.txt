# core: what every layer shares and nothing else: input errors, strict YAML access,
# resource lookup, the robot description read from URDF + robot.yaml. (DESIGN.md lists five
# layers; `control/` must not see `sim/`, yet both need the robot's links and joints, so these
# shared pieces live here instead of in either.)
file(GLOB EBBA_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ebba_core STATIC ${EBBA_CORE_SOURCES})
target_include_directories(ebba_core PUBLIC ${CMAKE_SOURCE_DIR})
# TinyXML 2.6 is urdfdom 3.0's own XML parser in Debian 12; the URDF loader checks the XML with
# it (line numbers, nesting depth) before urdfdom sees it.
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
target_link_libraries(ebba_core PUBLIC yaml-cpp Eigen3::Eigen PkgConfig::URDFDOM
                      PRIVATE PkgConfig::TINYXML)
target_compile_definitions(ebba_core PRIVATE EBBA_RESOURCE_DIR="${EBBA_RESOURCE_DIR}")

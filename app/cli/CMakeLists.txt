# ebba: the headless CLI. Every cmd_*.cpp registers one command (see cli.h); the commands are
# compiled into the executable itself so that their static registrations are kept.
file(GLOB EBBA_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ebba ${EBBA_CLI_SOURCES})
# Qt Gui only for headless painting (the experiment chart, QImage on the offscreen platform).
target_link_libraries(ebba PRIVATE ebba_generation ebba_station Qt5::Gui)
set_target_properties(ebba PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${EBBA_APP_RUNTIME_DIR})

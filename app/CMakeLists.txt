# app: the runtime and its front ends, one folder (and one CMake target) each; dependencies
# point down only:
#   station/     ebba_station    Qt-free runtime: Station, Session, recording, scoring, configurators
#   generation/  ebba_generation behavior and scenario generators, knowledge-base generation
#   cli/         ebba            the headless commands (each parse -> compute -> render)
#   gui/         ebba_gui        the operator station's window (Qt), and the ebba-station executable
# Both executables are written to build/app/ so that scripts find them in one place.
set(EBBA_APP_RUNTIME_DIR ${CMAKE_BINARY_DIR}/app)
add_subdirectory(station)
add_subdirectory(generation)
add_subdirectory(cli)
add_subdirectory(gui)

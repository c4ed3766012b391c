# app: the Station (Qt-free library used by both executables) and the executables
# `ebba` (headless CLI) and `ebba-station` (GUI).
#   *_main.cpp  the executables' entry points
#   cmd_*.cpp   one CLI command each (they register themselves, see cli.h)
#   gui_*.cpp   the GUI's application code (Qt)
#   the rest    the ebba_app_lib library (no Qt)
file(GLOB EBBA_APP_ALL CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(EBBA_APP_LIB_SOURCES ${EBBA_APP_ALL})
list(FILTER EBBA_APP_LIB_SOURCES EXCLUDE REGEX "/(cmd_|gui_)[^/]*\\.cpp$|_main\\.cpp$")
add_library(ebba_app_lib STATIC ${EBBA_APP_LIB_SOURCES})
target_include_directories(ebba_app_lib PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ebba_app_lib PUBLIC ebba_sim ebba_adaptation ebba_control ebba_core Threads::Threads
  nlohmann_json::nlohmann_json)

file(GLOB EBBA_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(ebba ebba_main.cpp ${EBBA_CMD_SOURCES})
target_link_libraries(ebba PRIVATE ebba_app_lib)

# The GUI application code is a library too, so that the GUI tests drive the real window.
file(GLOB EBBA_GUI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui_*.cpp)
add_library(ebba_gui STATIC ${EBBA_GUI_SOURCES})
set_target_properties(ebba_gui PROPERTIES AUTOMOC ON)
target_link_libraries(ebba_gui PUBLIC ebba_widgets ebba_app_lib)
add_executable(ebba-station station_main.cpp)
target_link_libraries(ebba-station PRIVATE ebba_gui)

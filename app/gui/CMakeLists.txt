# ebba_gui: the station window (a library, so that the GUI tests drive the real window), and
# the ebba-station executable.
set(EBBA_GUI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main_window.cpp)
add_library(ebba_gui STATIC ${EBBA_GUI_SOURCES})
set_target_properties(ebba_gui PROPERTIES AUTOMOC ON)
target_link_libraries(ebba_gui PUBLIC ebba_widgets ebba_station)
add_executable(ebba-station station_main.cpp)
target_link_libraries(ebba-station PRIVATE ebba_gui)
set_target_properties(ebba-station PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${EBBA_APP_RUNTIME_DIR})

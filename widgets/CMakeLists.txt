# widgets: Qt widgets that draw what they are given (snapshots, series, specs, scores) and
# emit what the user did. They do not own the simulation.
set(CMAKE_AUTOMOC ON)
find_path(QWT_INCLUDE_DIR qwt_plot.h PATHS /usr/include/qwt /usr/include/qwt-qt5 REQUIRED)
find_library(QWT_LIBRARY NAMES qwt-qt5 qwt REQUIRED)
find_package(Qt5 COMPONENTS Gamepad QUIET)
file(GLOB EBBA_WIDGETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ebba_widgets STATIC ${EBBA_WIDGETS_SOURCES})
target_include_directories(ebba_widgets PUBLIC ${CMAKE_SOURCE_DIR} ${OPENSCENEGRAPH_INCLUDE_DIRS}
  ${QWT_INCLUDE_DIR})
target_link_libraries(ebba_widgets PUBLIC ebba_sim ebba_control Qt5::Widgets Qt5::OpenGL
  ${OPENSCENEGRAPH_LIBRARIES} ${QWT_LIBRARY})
if(Qt5Gamepad_FOUND)
  target_link_libraries(ebba_widgets PUBLIC Qt5::Gamepad)
  target_compile_definitions(ebba_widgets PUBLIC EBBA_HAVE_GAMEPAD=1)
endif()

# widgets: Qt widgets that draw what they are given (snapshots, series, specs, scores) and
# emit what the user did. They do not own the simulation.
set(CMAKE_AUTOMOC ON)
file(GLOB EBBA_WIDGETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ebba_widgets STATIC ${EBBA_WIDGETS_SOURCES})
target_include_directories(ebba_widgets PUBLIC ${CMAKE_SOURCE_DIR} ${OPENSCENEGRAPH_INCLUDE_DIRS})
target_link_libraries(ebba_widgets PUBLIC ebba_sim Qt5::Widgets Qt5::OpenGL
  ${OPENSCENEGRAPH_LIBRARIES})

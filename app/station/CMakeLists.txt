# ebba_station: the Qt-free runtime every front end drives (GUI, CLI, experiments, tests).
file(GLOB EBBA_STATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ebba_station STATIC ${EBBA_STATION_SOURCES})
target_include_directories(ebba_station PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ebba_station PUBLIC ebba_sim ebba_adaptation ebba_control ebba_core
  Threads::Threads nlohmann_json::nlohmann_json)

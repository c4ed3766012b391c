# app: the Station (Qt-free library, used by both executables) and the executables
# `ebba` (headless CLI) and `ebba-station` (GUI).
file(GLOB EBBA_APP_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib_*.cpp)
add_library(ebba_app_lib STATIC cli.cpp ${EBBA_APP_LIB_SOURCES})
target_include_directories(ebba_app_lib PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ebba_app_lib PUBLIC ebba_sim ebba_adaptation ebba_core Threads::Threads
  nlohmann_json::nlohmann_json)

# Every cmd_*.cpp registers one command of the CLI.
file(GLOB EBBA_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(ebba ebba_main.cpp ${EBBA_CMD_SOURCES})
target_link_libraries(ebba PRIVATE ebba_app_lib)

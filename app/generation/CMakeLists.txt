# ebba_generation: the automated behavior evaluation of thesis 4.4.2 (generators, workers).
file(GLOB EBBA_GENERATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ebba_generation STATIC ${EBBA_GENERATION_SOURCES})
target_link_libraries(ebba_generation PUBLIC ebba_station)

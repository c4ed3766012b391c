# sim: the ODE simulation. Plain C++: no control, adaptation, Qt or OpenSceneGraph.
file(GLOB EBBA_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ebba_sim STATIC ${EBBA_SIM_SOURCES})
target_include_directories(ebba_sim PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ebba_sim PUBLIC ebba_core Eigen3::Eigen PkgConfig::ODE PkgConfig::URDFDOM)

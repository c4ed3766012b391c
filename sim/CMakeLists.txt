# sim: the ODE simulation. Plain C++: no control, adaptation, Qt or OpenSceneGraph.
add_library(ebba_sim STATIC
  world.cpp
)
target_include_directories(ebba_sim PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ebba_sim PUBLIC ebba_core Eigen3::Eigen PkgConfig::ODE PkgConfig::URDFDOM)

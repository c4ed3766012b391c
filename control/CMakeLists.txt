# control: locomotion (kinematics, CPG, posture, limbs, reflexes). Knows nothing of sim/.
file(GLOB EBBA_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ebba_control STATIC ${EBBA_CONTROL_SOURCES})
target_include_directories(ebba_control PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ebba_control PUBLIC ebba_core Eigen3::Eigen)

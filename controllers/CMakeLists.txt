# controllers: ARC, DRC, PID and FF-PID, ESO-BS, ADRC and PF-PI behind one interface, and the name registry.
add_library(hydroarc_controllers src/adrc.cpp src/arc.cpp src/dead_band.cpp src/eso_backstepping.cpp src/pid.cpp
  src/pressure_feedback.cpp src/registry.cpp)
target_include_directories(hydroarc_controllers PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
hydroarc_library(hydroarc_controllers controllers)
target_link_libraries(hydroarc_controllers PUBLIC hydroarc_common hydroarc_plant hydroarc_trajectories Eigen3::Eigen PRIVATE fmt::fmt)

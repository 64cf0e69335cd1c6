# plant: the emulated hydraulic swing joint, its sensors and its sampled integration.
add_library(hydroarc_plant
  src/actuator_model.cpp
  src/added_effect.cpp
  src/components/friction.cpp
  src/components/structure.cpp
  src/components/supply.cpp
  src/components/valve.cpp
  src/consistency.cpp
  src/effects.cpp
  src/hydraulic_joint.cpp
  src/profiles.cpp
  src/posture.cpp
  src/sampled_plant.cpp
  src/sensors.cpp
  src/ziggurat.cpp)
target_include_directories(hydroarc_plant PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
hydroarc_library(hydroarc_plant plant)
target_link_libraries(hydroarc_plant PUBLIC hydroarc_common Eigen3::Eigen PRIVATE fmt::fmt)

# trajectories: the paper's P2P S-curve and sine, analytic to the third derivative.
add_library(hydroarc_trajectories src/p2p.cpp src/sine.cpp)
target_include_directories(hydroarc_trajectories PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
hydroarc_library(hydroarc_trajectories trajectories)
# Only the ParamMeta declaration header of plant/ is used (no plant code is linked).
target_include_directories(hydroarc_trajectories PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/plant/include>)
target_link_libraries(hydroarc_trajectories PRIVATE fmt::fmt)

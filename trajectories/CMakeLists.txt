# trajectories: the paper's P2P S-curve and sine, analytic to the third derivative.
add_library(hydroarc_trajectories src/p2p.cpp src/sine.cpp)
target_include_directories(hydroarc_trajectories PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
hydroarc_library(hydroarc_trajectories trajectories)
target_link_libraries(hydroarc_trajectories PUBLIC hydroarc_common PRIVATE fmt::fmt)

# identification: the excitation experiment, the paper's filtered least squares and a Ceres fit.
# (It borrows the state-variable filter of controllers/, the same differentiator the ARC uses.)
add_library(hydroarc_identification src/excitation.cpp src/fit.cpp)
target_include_directories(hydroarc_identification PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
hydroarc_library(hydroarc_identification identification)
target_link_libraries(hydroarc_identification PUBLIC hydroarc_plant PRIVATE hydroarc_controllers Ceres::ceres fmt::fmt)

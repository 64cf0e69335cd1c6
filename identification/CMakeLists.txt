# identification: the excitation experiment, the paper's filtered least squares and a Ceres fit, and the
# valve's overlap from the same record (valve_overlap.cpp).
# It filters with common/'s differentiator, the one the controllers use, and knows no controller.
add_library(hydroarc_identification src/excitation.cpp src/fit.cpp src/valve_overlap.cpp)
target_include_directories(hydroarc_identification PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
hydroarc_library(hydroarc_identification identification)
target_link_libraries(hydroarc_identification PUBLIC hydroarc_plant PRIVATE hydroarc_common Ceres::ceres fmt::fmt)

# reports: the markdown report, its gnuplot figures and the claims check, from a study's files.
add_library(hydroarc_reports src/atomic_file.cpp src/claims.cpp src/figures.cpp src/noise_floor.cpp src/npy.cpp src/report.cpp src/study_data.cpp src/sweep.cpp
  src/tuning_spread.cpp src/verdict.cpp)
target_include_directories(hydroarc_reports PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
hydroarc_library(hydroarc_reports reports)
target_link_libraries(hydroarc_reports PRIVATE fmt::fmt)

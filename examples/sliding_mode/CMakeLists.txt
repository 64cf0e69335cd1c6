# A controller from outside the tree: built against the *installed* hydroarc package and
# loaded by `hydroarc study --plugin`. Build it with
#   cmake -S examples/sliding_mode -B build-smc -DCMAKE_PREFIX_PATH=<hydroarc install dir>
#   cmake --build build-smc
cmake_minimum_required(VERSION 3.25)
project(hydroarc_sliding_mode LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(hydroarc 0.1 CONFIG REQUIRED)

# MODULE: a library to be dlopen'ed, not linked. Only the registration functions are exported.
add_library(hydroarc_sliding_mode MODULE sliding_mode.cpp)
target_compile_options(hydroarc_sliding_mode PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(hydroarc_sliding_mode PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(hydroarc_sliding_mode PRIVATE hydroarc::controllers)
# Its copy of the static libraries stays private: the program has its own.
target_link_options(hydroarc_sliding_mode PRIVATE -Wl,--exclude-libs,ALL)

# A tiny engine-side consumer of wavanim::runtime, built two ways by
# tests/consumer/run.sh: against an installed tree (find_package) and
# through add_subdirectory of the source tree.
cmake_minimum_required(VERSION 3.25)
project(wavanim_consumer LANGUAGES CXX)
if(WAVANIM_SOURCE_DIR)
  set(WAVANIM_BUILD_TOOLS OFF CACHE BOOL "" FORCE)  # the runtime only
  add_subdirectory(${WAVANIM_SOURCE_DIR} wavanim)
else()
  find_package(wavanim CONFIG REQUIRED)
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE wavanim::runtime)

# Engine-side consumers of wavanim, built by tests/consumer/run.sh against an
# installed tree (find_package with components) and through add_subdirectory
# of the source tree (the runtime only): `consumer` links the runtime,
# `poser_consumer` (WAVANIM_CONSUMER_POSER=ON, installed tree) links
# pose_prior and ik, which the install holds without any offline library.
cmake_minimum_required(VERSION 3.25)
project(wavanim_consumer LANGUAGES CXX)
option(WAVANIM_CONSUMER_POSER "Also build the pose_prior + ik consumer" OFF)
if(WAVANIM_SOURCE_DIR)
  set(WAVANIM_BUILD_TOOLS OFF CACHE BOOL "" FORCE)  # the runtime only
  add_subdirectory(${WAVANIM_SOURCE_DIR} wavanim)
elseif(WAVANIM_CONSUMER_POSER)
  find_package(wavanim 0.1 CONFIG REQUIRED COMPONENTS runtime pose_prior ik)
else()
  find_package(wavanim 0.1 CONFIG REQUIRED)
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE wavanim::runtime)
if(WAVANIM_CONSUMER_POSER)
  add_executable(poser_consumer poser_main.cpp)
  target_link_libraries(poser_consumer PRIVATE wavanim::ik)
endif()

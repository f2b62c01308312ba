# wavanim::runtime — what an engine links. Standard library + GLM only.
add_library(wavanim_runtime
  src/clip.cpp
  src/clip_annotations.cpp
  src/clip_events.cpp
  src/crc32.cpp
  src/local_pose.cpp
  src/rotation.cpp
  src/root_motion.cpp
  src/skeleton.cpp
  src/wavelet.cpp
  src/wavelet_synthesis.cpp
  src/coefficient_planes.cpp
  src/packed_clip_builder.cpp
  src/compact_clip.cpp
  src/resident_payload.cpp
  src/resident_clip_builder.cpp
  src/resident_decode.cpp
  src/wavelet_clip.cpp
  src/sampling_job.cpp
  src/signal_pose.cpp
  src/clip_base_pose.cpp
  src/blending_job.cpp
  src/joint_mask.cpp
  src/two_bone_ik.cpp
  src/aim_ik_job.cpp
)
# The C API (wavanim/c/wavanim.h): not in the WebAssembly build (the viewer calls C++).
if(NOT EMSCRIPTEN)
  target_sources(wavanim_runtime PRIVATE src/c_api.cpp)
endif()
add_library(wavanim::runtime ALIAS wavanim_runtime)
set_target_properties(wavanim_runtime PROPERTIES EXPORT_NAME runtime OUTPUT_NAME wavanim_runtime)
target_include_directories(wavanim_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(wavanim_runtime PUBLIC glm::glm)
target_compile_features(wavanim_runtime PUBLIC cxx_std_20)
wavanim_warnings(wavanim_runtime)
wavanim_fuzz_coverage(wavanim_runtime)

install(TARGETS wavanim_runtime EXPORT wavanim-runtime-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

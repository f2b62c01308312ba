# libFuzzer targets, one per importer. Build with clang: scripts/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "WAVANIM_FUZZERS needs clang (CXX=clang++)")
endif()
# One per importer and per exporter (import -> export -> import), and a
# structure-aware generator of deep and wide hierarchies (fuzz_hierarchy).
foreach(target fuzz_bvh fuzz_asf_amc fuzz_gltf fuzz_acl_sjson fuzz_prior_asset fuzz_wclip fuzz_hierarchy fuzz_export_bvh fuzz_export_gltf)
  if(target MATCHES "^fuzz_export_")
    add_executable(${target} fuzz_export.cpp)
    target_compile_definitions(${target} PRIVATE WAVANIM_FUZZ_EXPORT_GLTF=$<STREQUAL:${target},fuzz_export_gltf>)
  else()
    add_executable(${target} ${target}.cpp)
  endif()
  target_link_libraries(${target} PRIVATE wavanim::bake wavanim::pose_prior)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  wavanim_fuzz_coverage(${target})
  wavanim_warnings(${target})
endforeach()

# wavanim::bake — offline: importers, exporters, metrics; and the `wavanim` tool.
add_library(wavanim_bake
  src/folder_walk.cpp
  src/foot_markers.cpp
  src/annotated_event.cpp
  src/clip_summary.cpp
  src/default_assets.cpp
  src/metrics.cpp
  src/tinygltf_implementation.cpp
  src/imported_clip.cpp
  src/pose_clip_writer.cpp
  src/pose_request.cpp
  src/retarget.cpp
  src/root_motion.cpp
  src/sjson.cpp
  src/unit_guess.cpp
  src/utf8.cpp
  src/wclip_sampler.cpp
  src/crowd_sampler.cpp
  src/import/import.cpp
  src/import/acl_sjson.cpp
  src/import/asf_amc.cpp
  src/import/resample_rate.cpp
  src/import/bvh.cpp
  src/import/gltf.cpp
  src/import/gltf_mesh.cpp
  src/import/wclip.cpp
  src/codec/annotated_bake.cpp
  src/codec/clip_annotation_writer.cpp
  src/codec/clip_signals.cpp
  src/codec/closed_loop_rounding.cpp
  src/codec/coefficient_prediction.cpp
  src/codec/foot_correction.cpp
  src/codec/reference_decoder.cpp
  src/codec/wavelet_clip_encoder.cpp
  src/codec/wavelet_clip_writer.cpp
)
# Not in the WebAssembly build (the viewer, web/wasm): the exporters, the
# codec's baselines, plots, the synthetic walk and events JSON, which the page
# does not use (the build compiles a fifth less); FBX and Collada through
# Assimp in a child process (no Assimp, no fork there: its import says so).
if(NOT EMSCRIPTEN)
  target_sources(wavanim_bake PRIVATE src/events_json.cpp src/svg_plot.cpp src/synthetic_walk.cpp src/export/bvh.cpp src/export/export.cpp
    src/export/gltf.cpp src/codec/pca_baseline.cpp src/codec/paper_baseline.cpp)
  target_sources(wavanim_bake PRIVATE src/import/assimp_scene.cpp src/import/assimp_snapshot.cpp)
  target_link_libraries(wavanim_bake PRIVATE assimp::assimp)
  target_compile_definitions(wavanim_bake PRIVATE WAVANIM_HAVE_ASSIMP)
endif()
add_library(wavanim::bake ALIAS wavanim_bake)
target_include_directories(wavanim_bake PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wavanim_bake PUBLIC wavanim::runtime wavanim::base wavanim::pose_prior wavanim::ik Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(wavanim_bake PRIVATE TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE TINYGLTF_NO_EXTERNAL_IMAGE TINYGLTF_USE_CPP14)
wavanim_warnings(wavanim_bake)
wavanim_fuzz_coverage(wavanim_bake)

if(EMSCRIPTEN)
  return()
endif()

# The commands as a library: the tool, and the Python module (python/), run them.
add_library(wavanim_cli STATIC cli/arguments.cpp cli/bake.cpp cli/compare.cpp cli/convert.cpp cli/demo.cpp cli/eval_poser.cpp cli/eval_prior.cpp
  cli/inspect.cpp cli/pose.cpp cli/pose_inputs.cpp cli/prior_rig_solve.cpp cli/retarget.cpp cli/train_prior.cpp cli/wclip_commands.cpp cli/view.cpp cli/rd.cpp
  cli/simulate_sensors.cpp cli/synthesis_commands.cpp cli/synthesis_inputs.cpp cli/eval_synth.cpp cli/check_sensor_model.cpp
  cli/capture_commands.cpp cli/capture_inputs.cpp cli/draco_baseline.cpp cli/eval_cloud.cpp)
target_include_directories(wavanim_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
# cpp-httplib (Debian's, a compiled library): `wavanim view`'s loopback server.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(wavanim_cli PUBLIC wavanim::bake wavanim::pose_prior wavanim::ik wavanim_synthesis wavanim_capture PRIVATE draco::draco nlohmann_json::nlohmann_json PkgConfig::HTTPLIB)
wavanim_warnings(wavanim_cli)
wavanim_unoptimised_under_sanitizers(wavanim_cli)
target_precompile_headers(wavanim_cli PRIVATE <nlohmann/json.hpp> <Eigen/Dense> <glm/glm.hpp> <string> <vector>)
add_executable(wavanim cli/main.cpp)
target_link_libraries(wavanim PRIVATE wavanim_cli)
wavanim_warnings(wavanim)
wavanim_unoptimised_under_sanitizers(wavanim)
install(TARGETS wavanim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Tools run from the build tree find the default prior trained into it.
set_source_files_properties(src/default_assets.cpp PROPERTIES COMPILE_DEFINITIONS "WAVANIM_BUILD_TREE=\"${CMAKE_BINARY_DIR}\"")
# The default pose prior, when scripts/train_default_prior.sh has trained one
# into this build tree (docs/poser.md#default-prior): share/wavanim beside bin/.
install(FILES ${CMAKE_BINARY_DIR}/share/wavanim/default.wprior DESTINATION ${CMAKE_INSTALL_DATADIR}/wavanim OPTIONAL)
# The browser viewer's page, when scripts/build_web.sh has built it into this
# build tree (docs/viewer.md): `wavanim view` finds it in share/wavanim/web.
install(DIRECTORY ${CMAKE_BINARY_DIR}/share/wavanim/web DESTINATION ${CMAKE_INSTALL_DATADIR}/wavanim OPTIONAL)

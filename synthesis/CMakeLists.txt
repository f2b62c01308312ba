# wavanim::synthesis — full-body motion from a few body-worn sensors (seed 001,
# docs/synthesis.md): the sensor model, sensor CSV, the models, their training
# and the .wsynth asset. Eigen, Spectra (LLE's eigenvectors), the pose prior's EM.
add_library(wavanim_synthesis
  src/column_table.cpp
  src/embedding.cpp
  src/motion_synthesizer.cpp
  src/sensor_layout.cpp
  src/sensor_simulation.cpp
  src/sensor_stream.cpp
  src/synthesis_asset.cpp
  src/synthesis_metrics.cpp
  src/synthesis_model.cpp
  src/synthesis_pose.cpp
  src/synthesis_training.cpp
)
add_library(wavanim::synthesis ALIAS wavanim_synthesis)
target_include_directories(wavanim_synthesis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wavanim_synthesis PUBLIC wavanim::runtime wavanim::pose_prior wavanim::bake Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
wavanim_warnings(wavanim_synthesis)
wavanim_fuzz_coverage(wavanim_synthesis)
target_precompile_headers(wavanim_synthesis PRIVATE <Eigen/Dense> <vector> <string>)

# wavanim::capture — a skeleton tracked through a stream of point clouds and
# the stream compressed as motion plus residuals (seed 000, docs/capture.md):
# PLY/PCD files, synthetic depth-camera clouds, ARTICP, the .wpcs stream.
# nanoflann (k-d trees), Eigen (fits), libpng and libjpeg (residual images).
find_package(nanoflann CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
add_library(wavanim_capture
  src/articulated_body.cpp
  src/articulated_icp.cpp
  src/capture_metrics.cpp
  src/cloud_files.cpp
  src/cloud_stream.cpp
  src/cloud_synthesis.cpp
  src/clustered_kd_tree.cpp
  src/image_codec.cpp
  src/lzf_decompress.cpp
  src/normal_estimation.cpp
  src/pcd_io.cpp
  src/ply_io.cpp
  src/point_cloud.cpp
  src/point_kd_tree.cpp
  src/skinned_surface.cpp
)
add_library(wavanim::capture ALIAS wavanim_capture)
target_include_directories(wavanim_capture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wavanim_capture PUBLIC wavanim::runtime wavanim::bake Eigen3::Eigen
                      PRIVATE nanoflann::nanoflann PNG::PNG JPEG::JPEG nlohmann_json::nlohmann_json)
wavanim_warnings(wavanim_capture)
wavanim_fuzz_coverage(wavanim_capture)

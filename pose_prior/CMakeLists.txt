# wavanim::pose_prior — pose vectors and (issue 5) the MFA prior. Eigen.
add_library(wavanim_pose_prior src/baselines.cpp src/mfa.cpp src/mfa_em.cpp src/mirror.cpp src/pose_set.cpp src/prior_asset.cpp)
add_library(wavanim::pose_prior ALIAS wavanim_pose_prior)
target_include_directories(wavanim_pose_prior PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(wavanim_pose_prior PUBLIC wavanim::runtime wavanim::bake Eigen3::Eigen PRIVATE Threads::Threads)
wavanim_warnings(wavanim_pose_prior)
wavanim_fuzz_coverage(wavanim_pose_prior)
target_precompile_headers(wavanim_pose_prior PRIVATE <Eigen/Dense> <vector> <string>)

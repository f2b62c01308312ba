# wavanim::pose_prior — pose vectors and the MFA prior. Runtime, base, Eigen:
# no importer, no codec (docs/architecture.md).
add_library(wavanim_pose_prior src/baselines.cpp src/mfa.cpp src/mirror.cpp src/pose_set.cpp src/prior_asset.cpp
  src/symmetric_eigen.cpp)
# EM training: not in the WebAssembly build (the viewer loads priors, it does not train them).
if(NOT EMSCRIPTEN)
  target_sources(wavanim_pose_prior PRIVATE src/mfa_em.cpp)
endif()
add_library(wavanim::pose_prior ALIAS wavanim_pose_prior)
set_target_properties(wavanim_pose_prior PROPERTIES EXPORT_NAME pose_prior OUTPUT_NAME wavanim_pose_prior)
target_include_directories(wavanim_pose_prior PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Threads REQUIRED)
target_link_libraries(wavanim_pose_prior PUBLIC wavanim::runtime wavanim::base Eigen3::Eigen PRIVATE Threads::Threads)
wavanim_warnings(wavanim_pose_prior)
wavanim_fuzz_coverage(wavanim_pose_prior)
target_precompile_headers(wavanim_pose_prior PRIVATE <Eigen/Dense> <vector> <string>)

install(TARGETS wavanim_pose_prior EXPORT wavanim-pose_prior-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

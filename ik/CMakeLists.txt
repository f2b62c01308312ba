# wavanim::ik — the poser: FK Jacobians, constraints, bounded LM, MAP solve.
# Runtime, pose_prior, Eigen: no importer, no codec (docs/architecture.md).
add_library(wavanim_ik src/bounded_lm.cpp src/constraints.cpp src/fk_jacobian.cpp src/poser.cpp src/root_alignment.cpp)
add_library(wavanim::ik ALIAS wavanim_ik)
set_target_properties(wavanim_ik PROPERTIES EXPORT_NAME ik OUTPUT_NAME wavanim_ik)
target_include_directories(wavanim_ik PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(wavanim_ik PUBLIC wavanim::runtime wavanim::pose_prior Eigen3::Eigen)
wavanim_warnings(wavanim_ik)
target_precompile_headers(wavanim_ik PRIVATE <Eigen/Dense> <vector> <string>)

install(TARGETS wavanim_ik EXPORT wavanim-ik-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

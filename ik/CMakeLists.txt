# wavanim::ik — the poser: FK Jacobians, constraints, bounded LM, MAP solve. Eigen.
add_library(wavanim_ik src/bounded_lm.cpp src/constraints.cpp src/fk_jacobian.cpp src/poser.cpp src/root_alignment.cpp)
add_library(wavanim::ik ALIAS wavanim_ik)
target_include_directories(wavanim_ik PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wavanim_ik PUBLIC wavanim::runtime wavanim::pose_prior Eigen3::Eigen)
wavanim_warnings(wavanim_ik)
target_precompile_headers(wavanim_ik PRIVATE <Eigen/Dense> <vector> <string>)

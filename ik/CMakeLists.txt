# wavanim::ik — the poser (issue 6); for now the analytic FK Jacobian. Eigen.
add_library(wavanim_ik src/fk_jacobian.cpp)
add_library(wavanim::ik ALIAS wavanim_ik)
target_include_directories(wavanim_ik PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wavanim_ik PUBLIC wavanim::runtime Eigen3::Eigen)
wavanim_warnings(wavanim_ik)

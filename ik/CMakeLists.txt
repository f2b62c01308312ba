# wavanim::ik — the poser: FK Jacobians, constraints, bounded LM, MAP solve.
# Runtime, pose_prior, Eigen: no importer, no codec (docs/architecture.md).
add_library(wavanim_ik src/bounded_lm.cpp src/constraints.cpp src/fk_jacobian.cpp src/poser.cpp src/root_alignment.cpp src/solver_skeleton.cpp)
# The poser's C API: not in the WebAssembly build (the viewer calls C++).
if(NOT EMSCRIPTEN)
  target_sources(wavanim_ik PRIVATE src/c_api.cpp)
endif()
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

# libwavanim_c.so: the C API (wavanim/c/wavanim.h and wavanim_poser.h) as one
# shared library, for languages that load C libraries (C# P/Invoke, Rust,
# Python ctypes). Not in sanitizer builds: a host process would need their runtime.
if(NOT WAVANIM_SANITIZE AND NOT WAVANIM_FUZZERS AND NOT WAVANIM_TSAN AND NOT EMSCRIPTEN)
  add_library(wavanim_c SHARED src/c_api.cpp ${PROJECT_SOURCE_DIR}/runtime/src/c_api.cpp)
  target_link_libraries(wavanim_c PRIVATE wavanim::ik)
  set_target_properties(wavanim_c PROPERTIES EXPORT_NAME c OUTPUT_NAME wavanim_c VERSION ${PROJECT_VERSION} SOVERSION 0)
  wavanim_warnings(wavanim_c)
  install(TARGETS wavanim_c EXPORT wavanim-ik-targets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()

cmake_minimum_required(VERSION 3.25)
project(wavanim VERSION 0.1.0 LANGUAGES C CXX)

# wavanim: wavelet animation compression, runtime and MAP poser.
# Modules (see docs/architecture.md):
#   runtime/     the only part an engine links (std + GLM, no exceptions in the hot path)
#   base/        errors, binary and text reading, atomic outputs (std only) for everything above the runtime
#   bake/        offline importers, exporters, metrics and the `wavanim` tool (+ tinygltf)
#   pose_prior/  pose vectors and priors (+ Eigen)
#   ik/          the poser (+ Eigen)
#   synthesis/   full-body motion from body-worn sensors (+ Eigen, Spectra)
#   capture/     skeleton tracking and compression of point-cloud streams (+ nanoflann, Eigen, libpng, libjpeg)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WAVANIM_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
# Parts of the suite (scripts/test.sh builds the core tests under the sanitizers
# and the data tests in the release build, so nothing is compiled twice).
option(WAVANIM_CORE_TESTS "Build the core tests (synthetic data)" ON)
option(WAVANIM_DATA_TESTS "Build the data tests (../shared/data; skip without it)" ON)
option(WAVANIM_BUILD_TOOLS "Build the bake, pose_prior and ik libraries and the wavanim tool" ON)
option(WAVANIM_BENCHMARKS "Build the wavanim-bench microbenchmarks" OFF)
option(WAVANIM_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(WAVANIM_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(WAVANIM_TSAN "Build everything with ThreadSanitizer (use with WAVANIM_BUILD_TOOLS=OFF: runtime + crowd)" OFF)
option(WAVANIM_WERROR "Treat warnings as errors" OFF)
option(WAVANIM_PYTHON "Build the wavanim Python module (python/; pybind11, NumPy)" OFF)

include(GNUInstallDirs)
include(cmake/WavanimWarnings.cmake)

if(EMSCRIPTEN)
  include(cmake/WasmDependencies.cmake)
else()
  find_package(glm CONFIG REQUIRED)
endif()

if(WAVANIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(WAVANIM_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

if(WAVANIM_FUZZERS)
  # Sanitizers everywhere; libFuzzer's coverage instrumentation only in the
  # libraries the fuzz targets exercise (wavanim_fuzz_coverage below), so
  # the tests and tools compile faster. The fuzz targets add
  # -fsanitize=fuzzer at link time (tests/fuzz).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
function(wavanim_fuzz_coverage target)
  if(WAVANIM_FUZZERS)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()
# Sanitizer builds compile test and tool code without optimisation (their
# hot paths are in the libraries, which keep the build type's flags).
# GLM's functions are inline templates: without GLM_FORCE_INLINE the linker
# may keep the unoptimised copy from a -O0 file for the whole program, and the
# libraries' vector maths then runs 5-10x slower under the sanitizers.
if(WAVANIM_SANITIZE OR WAVANIM_FUZZERS)
  add_compile_definitions(GLM_FORCE_INLINE)
endif()
function(wavanim_unoptimised_under_sanitizers target)
  if(WAVANIM_SANITIZE OR WAVANIM_FUZZERS)
    target_compile_options(${target} PRIVATE -O0)
  endif()
endfunction()

# The WebAssembly build (emcmake; scripts/build_web.sh): the runtime, the
# readers, the codec and the poser for the browser viewer (web/), nothing else.
if(EMSCRIPTEN)
  # Native WebAssembly exceptions: the readers report bad input by throwing.
  # SIMD128: the sampler's loops vectorise (forward playback 7-13 % faster,
  # random times 0-11 %; docs/benchmarks.md#viewer).
  add_compile_options(-fwasm-exceptions -msimd128)
  add_link_options(-fwasm-exceptions)
  set(WAVANIM_BUILD_TESTS OFF)
  add_subdirectory(runtime)
  add_subdirectory(base)
  add_subdirectory(pose_prior)
  add_subdirectory(ik)
  add_subdirectory(bake)
  add_subdirectory(web/wasm)
  return()
endif()

# The Python module is a shared object that links the static libraries.
if(WAVANIM_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
add_subdirectory(runtime)
if(WAVANIM_BUILD_TOOLS)
  find_package(Eigen3 3.3 CONFIG REQUIRED)
  find_package(nlohmann_json CONFIG REQUIRED)
  find_package(assimp CONFIG REQUIRED)  # FBX and Collada import (bake/src/import/assimp_scene.cpp)
  find_package(draco CONFIG REQUIRED)  # eval-cloud's baseline codec (the tool only)
  add_subdirectory(base)
  add_subdirectory(pose_prior)
  add_subdirectory(ik)
  add_subdirectory(bake)
  add_subdirectory(synthesis)
  add_subdirectory(capture)
endif()
add_subdirectory(examples)
if(WAVANIM_PYTHON AND WAVANIM_BUILD_TOOLS)
  add_subdirectory(python)
endif()

if(WAVANIM_BUILD_TESTS AND WAVANIM_BUILD_TOOLS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WAVANIM_BENCHMARKS AND WAVANIM_BUILD_TOOLS)
  add_subdirectory(tests/bench)
endif()
if(WAVANIM_FUZZERS AND WAVANIM_BUILD_TOOLS)
  add_subdirectory(tests/fuzz)
endif()

# ---- install + exported CMake package (find_package(wavanim CONFIG)) ----
include(CMakePackageConfigHelpers)
# One export set per component, so that a game that asks for the runtime only
# needs neither Eigen nor the libraries above it (cmake/wavanimConfig.cmake.in).
install(EXPORT wavanim-runtime-targets NAMESPACE wavanim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wavanim)
if(WAVANIM_BUILD_TOOLS)
  foreach(component base pose_prior ik)
    install(EXPORT wavanim-${component}-targets NAMESPACE wavanim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wavanim)
  endforeach()
endif()
configure_package_config_file(cmake/wavanimConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/wavanimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wavanim)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wavanimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
# pkg-config for build systems other than CMake (the runtime only).
configure_file(cmake/wavanim-runtime.pc.in ${CMAKE_CURRENT_BINARY_DIR}/wavanim-runtime.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wavanim-runtime.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wavanimConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/wavanimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wavanim)

find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Core tests: synthetic data only, pass on a fresh clone.
if(WAVANIM_CORE_TESTS)
add_executable(wavanim_tests
  acl_sjson_test.cpp
  asf_amc_test.cpp
  assimp_scene_test.cpp
  bvh_test.cpp
  capture_test.cpp
  cli_test.cpp
  codec_support.cpp
  codec_test.cpp
  root_motion_test.cpp
  closed_loop_rounding_test.cpp
  compact_clip_test.cpp
  resident_clip_test.cpp
  aim_ik_test.cpp
  paper_baseline_test.cpp
  coefficient_planes_test.cpp
  codec_cli_test.cpp
  fk_jacobian_test.cpp
  gltf_test.cpp
  metrics_test.cpp
  mfa_test.cpp
  mirror_test.cpp
  retarget_test.cpp
  pose_set_test.cpp
  poser_test.cpp
  prior_asset_test.cpp
  rotation_test.cpp
  runtime_test.cpp
  skeleton_fk_test.cpp
  synthesis_test.cpp
  wavelet_test.cpp
)
target_link_libraries(wavanim_tests PRIVATE wavanim::bake wavanim::pose_prior wavanim::ik wavanim::synthesis wavanim::capture GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(wavanim_tests PRIVATE WAVANIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" WAVANIM_TOOL="$<TARGET_FILE:wavanim>")
add_dependencies(wavanim_tests wavanim)
wavanim_warnings(wavanim_tests)
wavanim_unoptimised_under_sanitizers(wavanim_tests)
# Precompiled: the heavy headers most test files include (compile time dominates the test command).
# Clang only: with a precompiled <string>, GCC 12 reports false -Warray-bounds / -Wstringop-overflow
# inside std::char_traits.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  target_precompile_headers(wavanim_tests PRIVATE <gtest/gtest.h> <glm/glm.hpp> <glm/gtc/quaternion.hpp> <Eigen/Dense>
                            <nlohmann/json.hpp> <string> <vector> <random>)
endif()
gtest_discover_tests(wavanim_tests DISCOVERY_TIMEOUT 60)
endif()

# Hostile input through the tool, in every test build: under an address-space
# limit (RLIMIT_AS) in the plain build, under ASan's RSS limit in the
# sanitizer build (ASan reserves more address space than any such limit).
add_executable(wavanim_hostile_input_tests hostile_input_test.cpp)
target_link_libraries(wavanim_hostile_input_tests PRIVATE wavanim::bake GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(wavanim_hostile_input_tests PRIVATE WAVANIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" WAVANIM_TOOL="$<TARGET_FILE:wavanim>")
add_dependencies(wavanim_hostile_input_tests wavanim)
wavanim_warnings(wavanim_hostile_input_tests)
gtest_discover_tests(wavanim_hostile_input_tests DISCOVERY_TIMEOUT 60)

if(WAVANIM_DATA_TESTS)
# Data tests: use ../shared/data (or $WAVANIM_DATA) and skip without it.
add_executable(wavanim_data_tests
  data_asf_amc_vs_bvh_test.cpp
  data_capture_test.cpp
  data_codec_test.cpp
  data_fbx_test.cpp
  data_import_test.cpp
  data_pose_prior_test.cpp
  data_poser_test.cpp
  data_retarget_test.cpp
  data_synthesis_test.cpp
)
target_link_libraries(wavanim_data_tests PRIVATE wavanim::bake wavanim::pose_prior wavanim::ik wavanim::synthesis wavanim::capture GTest::gtest_main nlohmann_json::nlohmann_json
  assimp::assimp)  # the FBX test evaluates the scenes with Assimp itself
# The same tinygltf configuration as bake/ (the tests read files with tinygltf directly).
target_compile_definitions(wavanim_data_tests PRIVATE TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE TINYGLTF_NO_EXTERNAL_IMAGE TINYGLTF_USE_CPP14)
target_compile_definitions(wavanim_data_tests PRIVATE WAVANIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" WAVANIM_TOOL="$<TARGET_FILE:wavanim>")
add_dependencies(wavanim_data_tests wavanim)
wavanim_warnings(wavanim_data_tests)
gtest_discover_tests(wavanim_data_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS data)

endif()

# The exported CMake package and add_subdirectory both give a working
# wavanim::runtime to a consumer project (Release build only: they rebuild
# the runtime and need nothing from the sanitizers).
if(NOT WAVANIM_SANITIZE)
  add_test(NAME consumer_find_package
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh install ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/consumer_install)
  add_test(NAME consumer_add_subdirectory
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh subdirectory - ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/consumer_subdirectory)
  add_test(NAME consumer_find_package_poser
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh poser ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/consumer_poser)
  add_test(NAME consumer_pkg_config
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh pkgconfig ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/consumer_pkg_config)
  set_tests_properties(consumer_find_package consumer_find_package_poser consumer_add_subdirectory consumer_pkg_config PROPERTIES LABELS consumer)
endif()

# The C API: a C99 program exercises all of it (under ASan + UBSan in the
# sanitizer build), and a C# program (P/Invoke, Debian's mono) samples a clip
# through libwavanim_c.so and agrees with the C++ runtime (release build).
add_test(NAME c_api_inputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/c_api/make_inputs.sh $<TARGET_FILE:wavanim> ${CMAKE_CURRENT_BINARY_DIR}/c_api)
set_tests_properties(c_api_inputs PROPERTIES FIXTURES_SETUP c_api_inputs)
if(WAVANIM_CORE_TESTS)
  add_executable(wavanim_c_api_test c_api/c_api_test.c)
  target_link_libraries(wavanim_c_api_test PRIVATE wavanim::ik)
  set_target_properties(wavanim_c_api_test PROPERTIES LINKER_LANGUAGE CXX C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  wavanim_warnings(wavanim_c_api_test)
  add_test(NAME c_api COMMAND wavanim_c_api_test ${CMAKE_CURRENT_BINARY_DIR}/c_api/walk.wclip ${CMAKE_CURRENT_BINARY_DIR}/c_api/walk.wprior)
  set_tests_properties(c_api PROPERTIES FIXTURES_REQUIRED c_api_inputs)
endif()
if(TARGET wavanim_c)
  add_executable(wavanim_reference_pose c_api/reference_pose.cpp)
  target_link_libraries(wavanim_reference_pose PRIVATE wavanim::runtime)
  wavanim_warnings(wavanim_reference_pose)
  find_program(WAVANIM_MCS mcs)
  find_program(WAVANIM_MONO mono)
  if(WAVANIM_MCS AND WAVANIM_MONO)
    add_test(NAME c_api_csharp
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/c_api/run_csharp.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE_DIR:wavanim_c>
                     $<TARGET_FILE:wavanim_reference_pose> ${CMAKE_CURRENT_BINARY_DIR}/c_api/walk.wclip ${CMAKE_CURRENT_BINARY_DIR}/c_api/csharp)
    set_tests_properties(c_api_csharp PROPERTIES FIXTURES_REQUIRED c_api_inputs)
  else()
    message(STATUS "mcs or mono not found (scripts/install_deps.sh installs mono-mcs): the C# consumer test is not built")
  endif()
endif()

# The scripted drag runs headless with a few steps.
add_test(NAME example_drag COMMAND wavanim-drag --builtin --steps 5 --pin-steps 3 --quiet)
set_tests_properties(example_drag PROPERTIES PASS_REGULAR_EXPRESSION "8 steps:")

# The crowd runs headless with a few characters.
add_test(NAME example_crowd COMMAND wavanim-crowd --characters 8 --frames 20 --threads 2 --quiet)
set_tests_properties(example_crowd PROPERTIES PASS_REGULAR_EXPRESSION "20 frames done")

# The puppet streams a few simulated sensor frames through a built-in model.
if(TARGET wavanim-puppet)
  add_test(NAME example_puppet COMMAND wavanim-puppet --frames 30 --quiet)
  set_tests_properties(example_puppet PROPERTIES PASS_REGULAR_EXPRESSION "30 frames done")
endif()
# The capture example tracks and codes a few synthetic point-cloud frames.
if(TARGET wavanim-capture)
  add_test(NAME example_capture COMMAND wavanim-capture --frames 8 --points 3000 --quiet)
  set_tests_properties(example_capture PROPERTIES PASS_REGULAR_EXPRESSION "8 frames done")
endif()

if(WAVANIM_CORE_TESTS)
# The per-frame path makes no heap allocation (own executable: it replaces operator new).
add_executable(wavanim_no_allocation_test no_allocation_test.cpp)
target_link_libraries(wavanim_no_allocation_test PRIVATE wavanim::bake wavanim::synthesis)
wavanim_warnings(wavanim_no_allocation_test)
add_test(NAME runtime_no_allocation COMMAND wavanim_no_allocation_test)
endif()

# The Python module (python/): its pytest suite and the notebook-style example,
# with Debian's Python and the module built here.
if(TARGET _wavanim)
  set(wavanim_python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python;WAVANIM_TOOL=$<TARGET_FILE:wavanim>;WAVANIM_BUILD_DIR=${PROJECT_BINARY_DIR}")
  add_test(NAME python_tests COMMAND ${WAVANIM_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  add_test(NAME python_quickstart COMMAND ${WAVANIM_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/quickstart.py ${CMAKE_CURRENT_BINARY_DIR}/python_quickstart)
  set_tests_properties(python_tests python_quickstart PROPERTIES ENVIRONMENT "${wavanim_python_env}")
endif()

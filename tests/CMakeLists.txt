find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Core tests: synthetic data only, pass on a fresh clone.
add_executable(wavanim_tests
  rotation_test.cpp
)
target_link_libraries(wavanim_tests PRIVATE wavanim::bake GTest::gtest_main)
target_compile_definitions(wavanim_tests PRIVATE WAVANIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wavanim_warnings(wavanim_tests)
gtest_discover_tests(wavanim_tests DISCOVERY_TIMEOUT 60)

# Data tests: use ../shared/data (or $WAVANIM_DATA) and skip without it.
add_executable(wavanim_data_tests
  data_asf_amc_vs_bvh_test.cpp
)
target_link_libraries(wavanim_data_tests PRIVATE wavanim::bake GTest::gtest_main)
target_compile_definitions(wavanim_data_tests PRIVATE WAVANIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wavanim_warnings(wavanim_data_tests)
gtest_discover_tests(wavanim_data_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS data)

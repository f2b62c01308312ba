find_package(benchmark CONFIG REQUIRED)
add_executable(wavanim-bench annotation_bench.cpp bench_main.cpp poser_bench.cpp runtime_bench.cpp)
target_link_libraries(wavanim-bench PRIVATE wavanim::bake wavanim::pose_prior wavanim::ik benchmark::benchmark)
wavanim_warnings(wavanim-bench)

# The poser's Ceres baseline (poser_bench.cpp), when libceres-dev is installed
# (scripts/install_deps.sh --bench); the benchmark builds without it.
find_package(Ceres QUIET)
if(Ceres_FOUND)
  target_link_libraries(wavanim-bench PRIVATE Ceres::ceres)
  target_compile_definitions(wavanim-bench PRIVATE WAVANIM_HAVE_CERES)
endif()

# Times SamplingJob::Run on one .wclip (forward, random, clip-flushed cold,
# the random / forward ratio): the A/B harness behind docs/benchmarks.md's
# per-change rows. The runtime library alone, no Google Benchmark.
add_executable(wavanim-sample-timing sample_timing.cpp)
target_link_libraries(wavanim-sample-timing PRIVATE wavanim::runtime)
wavanim_warnings(wavanim-sample-timing)

# The bytes of the resident layouts compared in docs/runtime.md#resident-layout.
add_executable(wavanim-resident-study resident_layout_study.cpp)
target_link_libraries(wavanim-resident-study PRIVATE wavanim::runtime)
wavanim_warnings(wavanim-resident-study)

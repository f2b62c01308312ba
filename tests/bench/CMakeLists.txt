find_package(benchmark CONFIG REQUIRED)
add_executable(wavanim-bench bench_main.cpp poser_bench.cpp runtime_bench.cpp)
target_link_libraries(wavanim-bench PRIVATE wavanim::bake wavanim::pose_prior wavanim::ik benchmark::benchmark)
wavanim_warnings(wavanim-bench)

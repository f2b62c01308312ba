find_package(benchmark CONFIG REQUIRED)
add_executable(wavanim-bench bench_main.cpp runtime_bench.cpp)
target_link_libraries(wavanim-bench PRIVATE wavanim::bake wavanim::pose_prior benchmark::benchmark)
wavanim_warnings(wavanim-bench)

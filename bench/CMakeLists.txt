# Benchmarks (Google Benchmark): not run by ctest for their numbers; a smoke
# test only checks that they still run.
find_package(benchmark REQUIRED)
add_executable(korevo-bench bench_primitives.cpp bench_camera.cpp bench_camera_pinned.cpp bench_simulation.cpp)
target_link_libraries(korevo-bench PRIVATE korevo_core korevo_evolve korevo_desktop benchmark::benchmark OpenCV::core OpenCV::imgproc)
add_test(NAME bench_smoke COMMAND korevo-bench --benchmark_min_time=0.001 --benchmark_filter=MEDIAN|programs|camera|run20s/reference)
target_link_libraries(korevo-bench PRIVATE korevo_calibration)
target_compile_definitions(korevo-bench PRIVATE KOREVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

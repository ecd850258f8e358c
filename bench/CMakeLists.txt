# Google Benchmark programs (not timed tests). Each target links plumb::plumb.
# Run: cmake --build BUILD --target bench_model && BUILD/bench/bench_model
function(plumb_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE plumb::plumb plumb_private_headers benchmark::benchmark)
endfunction()

plumb_benchmark(bench_model bench_model.cpp)
plumb_benchmark(bench_correct bench_correct.cpp)
plumb_benchmark(bench_interpolate bench_interpolate.cpp)
plumb_benchmark(bench_las bench_las.cpp)
plumb_benchmark(bench_csv_io bench_csv_io.cpp)
plumb_benchmark(bench_log_blocks bench_log_blocks.cpp)
# Not a benchmark: the interpolation variants measured for docs/interpolation.md
# (run by bench/interpolation_sweep.sh).
add_executable(interpolation_variants interpolation_variants.cpp)
target_link_libraries(interpolation_variants PRIVATE plumb::plumb plumb_private_headers)
# The live feed's latency and a pipe's throughput through the executable.
if(TARGET plumb_cli)
  plumb_benchmark(bench_live bench_live.cpp)
  target_compile_definitions(bench_live PRIVATE PLUMB_EXE="$<TARGET_FILE:plumb_cli>")
  add_dependencies(bench_live plumb_cli)
endif()

# Benchmark programs, configured only with -DISOKIT_BUILD_BENCHMARKS=ON and built on request
# (`cmake --build build --target benchmarks`), never by ctest. Each prints its figures;
# BENCHMARKS.md records them with the machine and the command.
find_package(benchmark REQUIRED)
find_package(nlohmann_json REQUIRED)  # bench_bake
add_custom_target(benchmarks)

# isokit_benchmark(NAME SOURCE LIBS...): one program, excluded from the default build.
function(isokit_benchmark name source)
  add_executable(${name} EXCLUDE_FROM_ALL ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/${source})
  target_link_libraries(${name} PRIVATE ${ARGN})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)  # build/tests/NAME
  add_dependencies(benchmarks ${name})
endfunction()

# --- gradient field ---
isokit_benchmark(bench_gradient gradient_throughput.cpp isokit::gradient isokit::samples benchmark::benchmark)
isokit_benchmark(bench_gradient_memory gradient_memory.cpp isokit::gradient isokit::samples)
# --- other modules add their programs below, one block each ---
# --- `--gradient auto` against the best fixed filter, case by case ---
isokit_benchmark(evaluate_auto_filter evaluate_auto_filter.cpp isokit::extract isokit::samples)
# --- dividing cubes ---
isokit_benchmark(bench_dividing_cubes dividing_cubes_torus.cpp isokit::surface isokit::samples)
# --- marching cubes ---
isokit_benchmark(bench_marching_cubes marching_cubes_bench.cpp isokit::surface isokit::samples)
# --- export formats ---
isokit_benchmark(bench_export export_formats.cpp isokit::export isokit::surface isokit::samples)
# --- renderer: BVH build and rays per second ---
isokit_benchmark(bench_render render_throughput.cpp isokit::render isokit::surface isokit::samples)
# --- end renderer ---
# --- normal-map bake: fidelity and speed figures (bake) ---
find_package(nlohmann_json REQUIRED)
isokit_benchmark(bench_bake bake_figures.cpp isokit::bake isokit::io isokit::samples nlohmann_json::nlohmann_json)

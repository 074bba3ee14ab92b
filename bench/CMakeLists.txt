# bsc-bench: every bench_*.cpp, one Google Benchmark executable. Benchmarks that need the
# development data skip with a message when ../shared is absent.
file(GLOB BSC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(bsc-bench ${BSC_BENCH_SOURCES})
bsc_unity_build(bsc-bench)
# OpenMeshTools: decimation and subdivision to make the 2.5k-160k scaling meshes.
target_link_libraries(bsc-bench PRIVATE bsc_pipeline benchmark::benchmark benchmark::benchmark_main
  OpenMeshCore OpenMeshTools)
target_compile_definitions(bsc-bench PRIVATE BSC_SHARED_DIR="${BSC_SHARED_DIR}")

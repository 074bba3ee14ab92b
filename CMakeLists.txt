cmake_minimum_required(VERSION 3.25)
project(bsc_rig VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BSC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BSC_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(BSC_BUILD_VIEWER "Build the OpenGL engine and the viewer" ON)
option(BSC_BUILD_FUZZERS "Build libFuzzer targets (clang only)" OFF)
option(BSC_PRECOMPILE_HEADERS "Precompile Eigen and standard headers (faster builds)" ON)
option(BSC_UNITY_BUILD "Compile each library's sources several per translation unit (faster builds)" ON)
# Most of a file's compile time here is the code generated for the templates it uses
# (Eigen, CLI11, nlohmann::json), not parsing: compiled eight files per translation unit,
# each instantiation is generated once per batch (the command line builds 4x faster, the
# pipeline library 2x). Helpers of different files must therefore have different names
# even inside anonymous namespaces.
function(bsc_unity_build target)
  if(BSC_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    # GCC warns when a class of a file holds a type from that file's anonymous namespace
    # and the file is not the translation unit's main file, which in a unity build it
    # never is: a warning about the build's layout, not the code.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-subobject-linkage)
    endif()
  endif()
endfunction()
set(BSC_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined | thread | empty")
set(BSC_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "Development data beside the checkout (tests skip when it is absent)")

add_compile_options(-Wall -Wextra)
# x86-64-v3 (AVX2, FMA, BMI2): Eigen's dense kernels run 4 doubles wide with fused
# multiply-adds. Crane, 100 eigenpairs (bench BM_Spectrum): 10k vertices 0.88 -> 0.65 s,
# 160k 33 -> 24 s with Lanczos, 18 s with the block solver, which needs them to pay off.
# AUTO builds for it when the building machine runs such code (the binaries are then for
# machines like it); OFF builds for every x86-64.
set(BSC_X86_64_V3 AUTO CACHE STRING "Build for x86-64-v3 (AVX2, FMA, BMI2): AUTO | ON | OFF")
if(BSC_X86_64_V3 STREQUAL "AUTO")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
    include(CheckCXXSourceRuns)
    set(CMAKE_REQUIRED_FLAGS -march=x86-64-v3)
    check_cxx_source_runs([=[
      int main() {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
               __builtin_cpu_supports("bmi2") ? 0 : 1;
      }]=] BSC_HOST_RUNS_X86_64_V3)
    unset(CMAKE_REQUIRED_FLAGS)
  endif()
  set(BSC_USE_X86_64_V3 ${BSC_HOST_RUNS_X86_64_V3})
else()
  set(BSC_USE_X86_64_V3 ${BSC_X86_64_V3})
endif()
if(BSC_USE_X86_64_V3)
  # Every target alike: Eigen's types must have one layout across the project.
  add_compile_options(-march=x86-64-v3)
  message(STATUS "Building for x86-64-v3 (AVX2, FMA)")
endif()
# UBSan's null, alignment, object-size and pointer-overflow checks instrument every memory
# access: a fifth of the sanitizer build's compile time (Eigen inlines thousands of them), for
# faults AddressSanitizer reports already (null dereferences, out-of-bounds accesses) or that
# x86 makes harmless. BSC_UBSAN_MEMORY_CHECKS=ON keeps them.
option(BSC_UBSAN_MEMORY_CHECKS "With BSC_SANITIZE=...undefined: also UBSan's per-access checks" OFF)
if(BSC_SANITIZE)
  add_compile_options(-fsanitize=${BSC_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${BSC_SANITIZE})
  if(BSC_SANITIZE MATCHES "undefined" AND NOT BSC_UBSAN_MEMORY_CHECKS)
    add_compile_options(-fno-sanitize=null,alignment,object-size,pointer-overflow)
  endif()
endif()

# In the sanitizer builds, the code that only drives the pipeline (command line, viewer,
# engine) is compiled without optimisation: about 35 % less compile time for it, while the
# instrumented pipeline it calls keeps -O1. Not the tests: their own checks (dense
# references, products over whole spectra) then took ~55 s longer under AddressSanitizer,
# more than the ~45 s of compile time it saved.
function(bsc_driver_code target)
  if(BSC_SANITIZE)
    target_compile_options(${target} PRIVATE -O0)
  endif()
endfunction()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")
include(Dependencies)

add_subdirectory(pipeline)
if(BSC_BUILD_VIEWER)
  add_subdirectory(engine)
  add_subdirectory(ui)
endif()
if(BSC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BSC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(BSC_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

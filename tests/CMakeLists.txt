include(GoogleTest)

# Generated shapes and paths shared by every test.
file(GLOB BSC_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(bsc_test_support STATIC ${BSC_TEST_SUPPORT_SOURCES})
target_include_directories(bsc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(bsc_test_support PUBLIC bsc_pipeline GTest::gtest)
target_compile_definitions(bsc_test_support PUBLIC
  BSC_SHARED_DIR="${BSC_SHARED_DIR}"
  BSC_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  BSC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  BSC_CLI_PATH="$<TARGET_FILE:bsc>")
# GoogleTest, Eigen and the standard headers, parsed once and reused by every test executable.
if(BSC_PRECOMPILE_HEADERS)
  target_precompile_headers(bsc_test_support PRIVATE
    <algorithm> <cmath> <filesystem> <functional> <string> <vector>
    <Eigen/Core> <Eigen/Geometry> <Eigen/Sparse> <gtest/gtest.h>)
endif()

# Real-client checks of exported glTF (tests/gltf, test_gltf_clients): also run them on every
# .glb in this directory (or in the BSC_GLTF_CHECK_DIR environment variable of `ctest`).
set(BSC_GLTF_CHECK_DIR "" CACHE PATH "Directory of .glb files for the glTF client checks (optional)")

# One executable per test_*.cpp. Files named test_*threads*.cpp carry the label
# "threads" (the ThreadSanitizer job runs those); test_*viewer*/engine* need the engine;
# the label "slow" marks those the sanitizer pass leaves out (see below).
file(GLOB BSC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${BSC_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  if(NOT BSC_BUILD_VIEWER AND (name MATCHES "engine" OR name MATCHES "viewer"))
    continue()
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE bsc_test_support GTest::gtest_main)
  if(BSC_PRECOMPILE_HEADERS)
    target_precompile_headers(${name} REUSE_FROM bsc_test_support)
  endif()
  if(name MATCHES "engine")
    target_link_libraries(${name} PRIVATE bsc_engine)
  endif()
  if(name MATCHES "viewer")
    # The viewer's library (worker, scene data, scripts) and the built executable.
    target_link_libraries(${name} PRIVATE bsc_viewer)
    target_compile_definitions(${name} PRIVATE BSC_VIEWER_PATH="$<TARGET_FILE:bsc-viewer>")
    add_dependencies(${name} bsc-viewer)
  endif()
  add_dependencies(${name} bsc)
  set(properties LABELS unit)
  # Mesa (llvmpipe, EGL, OSMesa) keeps allocations LeakSanitizer reports: no leak check for
  # the tests that open an OpenGL context (directly or through bsc-viewer).
  if(BSC_SANITIZE MATCHES "address" AND (name MATCHES "engine" OR name MATCHES "viewer"))
    list(APPEND properties ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
  if(name STREQUAL "test_gltf_clients" AND BSC_GLTF_CHECK_DIR)
    list(APPEND properties ENVIRONMENT "BSC_GLTF_CHECK_DIR=${BSC_GLTF_CHECK_DIR}")
  endif()
  gtest_discover_tests(${name} PROPERTIES ${properties} DISCOVERY_TIMEOUT 60)
  # More than one label cannot pass through gtest_discover_tests' PROPERTIES (the list is
  # split into separate arguments: only "unit" would stick), so extra labels are set by a
  # script ctest runs after the discovered tests are defined (${name}_TESTS lists them).
  set(labels unit)
  if(name MATCHES "threads")
    list(APPEND labels threads)
  endif()
  if(name STREQUAL "test_gltf_clients")
    list(APPEND labels gltf-clients)
  endif()
  # "slow": too slow under the sanitizers for CI (scripts/test.sh runs them in the release
  # pass only): repeated full runs of the job (faults), many shapes through every stage,
  # the viewer started once per bad file, the rig job on point sets and on meshes.
  if(name MATCHES "faults" OR name STREQUAL "test_bad_input_shapes" OR name STREQUAL "test_bad_input_viewer"
     OR name STREQUAL "test_point_set_rig")
    list(APPEND labels slow)
  endif()
  if(NOT labels STREQUAL "unit")
    set(label_script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
    file(WRITE "${label_script}"
      "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${labels}\")\nendif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${label_script}")
  endif()
endforeach()

# bsc-gltf-check FILE...: the client checks on any .glb / .gltf (scripts/check-gltf.sh).
add_executable(bsc-gltf-check ${CMAKE_CURRENT_SOURCE_DIR}/tools/bsc_gltf_check.cpp)
target_link_libraries(bsc-gltf-check PRIVATE bsc_test_support)

# bsc-subdivide IN OUT N: Loop subdivision (scripts/scale-check.sh builds its large meshes).
add_executable(bsc-subdivide ${CMAKE_CURRENT_SOURCE_DIR}/tools/bsc_subdivide.cpp)
target_link_libraries(bsc-subdivide PRIVATE bsc_pipeline)

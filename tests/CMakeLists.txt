include(GoogleTest)

# Generated shapes and paths shared by every test.
file(GLOB BSC_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(bsc_test_support STATIC ${BSC_TEST_SUPPORT_SOURCES})
bsc_unity_build(bsc_test_support)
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

# The test_*.cpp files, grouped into a few executables (each a unity build: the test files
# share most of what they instantiate, so a group builds several times faster than one
# executable per file). Test names stay as they are; the groups only carry what their files
# need:
#   test_unit            everything else
#   test_threads         test_*threads*.cpp (label "threads": the ThreadSanitizer job runs those)
#   test_engine          test_engine_*.cpp (the OpenGL engine)
#   test_viewer          test_viewer_*.cpp (the viewer's library and the bsc-viewer executable)
#   test_viewer_threads  both of the last two
#   test_slow            label "slow": too slow under the sanitizers for CI (scripts/test.sh
#                        runs them in the release pass only; sanitizer builds leave them out):
#                        repeated full runs of the job (faults), many shapes through every
#                        stage, the viewer started once per bad file, the rig job on point
#                        sets and on meshes, with and without a rig round, on remeshed frames
#   test_gltf_clients    real-client checks of exported glTF (label "gltf-clients")
file(GLOB BSC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
set(BSC_TEST_GROUPS test_unit test_threads test_engine test_viewer test_viewer_threads test_slow test_gltf_clients)
foreach(group ${BSC_TEST_GROUPS})
  set(${group}_sources "")
  set(${group}_engine OFF)
  set(${group}_viewer OFF)
endforeach()
foreach(source ${BSC_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  set(gl OFF)
  if(name MATCHES "engine" OR name MATCHES "viewer")
    set(gl ON)
  endif()
  if(gl AND NOT BSC_BUILD_VIEWER)
    continue()
  endif()
  if(name MATCHES "faults" OR name STREQUAL "test_bad_input_shapes" OR name STREQUAL "test_bad_input_viewer"
     OR name STREQUAL "test_point_set_rig" OR name STREQUAL "test_rig_rounds"
     OR name STREQUAL "test_keyframes" OR name STREQUAL "test_remeshed_frames"
     OR name STREQUAL "test_holed_frames" OR name STREQUAL "test_matching_resolution")
    set(group test_slow)
  elseif(name STREQUAL "test_gltf_clients")
    set(group test_gltf_clients)
  elseif(name MATCHES "threads")
    set(group test_threads)
    if(name MATCHES "viewer")
      set(group test_viewer_threads)
    endif()
  elseif(name MATCHES "engine")
    set(group test_engine)
  elseif(name MATCHES "viewer")
    set(group test_viewer)
  else()
    set(group test_unit)
  endif()
  list(APPEND ${group}_sources ${source})
  if(name MATCHES "engine")
    set(${group}_engine ON)
  endif()
  if(name MATCHES "viewer")
    set(${group}_viewer ON)
  endif()
endforeach()
if(BSC_SANITIZE)
  set(test_slow_sources "")
endif()

foreach(group ${BSC_TEST_GROUPS})
  set(sources ${${group}_sources})
  if(NOT sources)
    continue()
  endif()
  add_executable(${group} ${sources})
  bsc_unity_build(${group})
  target_link_libraries(${group} PRIVATE bsc_test_support GTest::gtest_main)
  if(BSC_PRECOMPILE_HEADERS)
    target_precompile_headers(${group} REUSE_FROM bsc_test_support)
  endif()
  set(text "")
  foreach(source ${sources})
    file(READ ${source} source_text)
    string(APPEND text "${source_text}")
  endforeach()
  if(${group}_engine)
    target_link_libraries(${group} PRIVATE bsc_engine)
  endif()
  if(${group}_viewer)
    # The viewer's library (worker, scene data, scripts) and the built executable.
    target_link_libraries(${group} PRIVATE bsc_viewer)
    target_compile_definitions(${group} PRIVATE BSC_VIEWER_PATH="$<TARGET_FILE:bsc-viewer>")
    # Only groups that start the executable wait for it (not the ThreadSanitizer build's).
    if(text MATCHES "BSC_VIEWER_PATH")
      add_dependencies(${group} bsc-viewer)
    endif()
  endif()
  # Groups that run the command line (run_bsc or BSC_CLI_PATH) need it built; the others do
  # not wait for it (the ThreadSanitizer build then compiles no command-line code).
  if(text MATCHES "run_bsc\\(|BSC_CLI_PATH")
    add_dependencies(${group} bsc)
  endif()
  set(properties LABELS unit)
  # Mesa (llvmpipe, EGL, OSMesa) keeps allocations LeakSanitizer reports: no leak check for
  # the tests that open an OpenGL context (directly or through bsc-viewer).
  if(BSC_SANITIZE MATCHES "address" AND (${group}_engine OR ${group}_viewer))
    list(APPEND properties ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
  if(group STREQUAL "test_gltf_clients" AND BSC_GLTF_CHECK_DIR)
    list(APPEND properties ENVIRONMENT "BSC_GLTF_CHECK_DIR=${BSC_GLTF_CHECK_DIR}")
  endif()
  gtest_discover_tests(${group} PROPERTIES ${properties} DISCOVERY_TIMEOUT 60)
  # More than one label cannot pass through gtest_discover_tests' PROPERTIES (the list is
  # split into separate arguments: only "unit" would stick), so extra labels are set by a
  # script ctest runs after the discovered tests are defined (${group}_TESTS lists them).
  set(labels unit)
  if(group MATCHES "threads")
    list(APPEND labels threads)
  endif()
  if(group STREQUAL "test_gltf_clients")
    list(APPEND labels gltf-clients)
  endif()
  if(group STREQUAL "test_slow")
    list(APPEND labels slow)
  endif()
  if(NOT labels STREQUAL "unit")
    set(label_script "${CMAKE_CURRENT_BINARY_DIR}/${group}_labels.cmake")
    file(WRITE "${label_script}"
      "if(${group}_TESTS)\n  set_tests_properties(\${${group}_TESTS} PROPERTIES LABELS \"${labels}\")\nendif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${label_script}")
  endif()
endforeach()

# bsc-gltf-check FILE...: the client checks on any .glb / .gltf (scripts/check-gltf.sh).
add_executable(bsc-gltf-check ${CMAKE_CURRENT_SOURCE_DIR}/tools/bsc_gltf_check.cpp)
target_link_libraries(bsc-gltf-check PRIVATE bsc_test_support)
bsc_driver_code(bsc-gltf-check)

# bsc-subdivide IN OUT N: Loop subdivision (scripts/scale-check.sh builds its large meshes).
add_executable(bsc-subdivide ${CMAKE_CURRENT_SOURCE_DIR}/tools/bsc_subdivide.cpp)
target_link_libraries(bsc-subdivide PRIVATE bsc_pipeline)

# bsc_pipeline: the method as a library, no OpenGL. One concept per file; every .cpp
# in this directory belongs to the library.
file(GLOB BSC_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_subdirectory(flow)
add_library(bsc_pipeline STATIC ${BSC_PIPELINE_SOURCES})
target_include_directories(bsc_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bsc_pipeline
  PUBLIC Eigen3::Eigen Threads::Threads nlohmann_json::nlohmann_json
  PRIVATE nanoflann::nanoflann bsc_flow
  PRIVATE OpenMeshCore OpenMeshTools bsc_cholmod Spectra::Spectra TinyGLTF::TinyGLTF)
target_compile_definitions(bsc_pipeline PUBLIC BSC_VERSION="${PROJECT_VERSION}")
bsc_unity_build(bsc_pipeline)
# Eigen and the standard headers nearly every file includes, parsed once per build: about a
# third of each file's compile time (CI builds the library three times).
if(BSC_PRECOMPILE_HEADERS)
  target_precompile_headers(bsc_pipeline PRIVATE
    <algorithm> <cmath> <functional> <limits> <memory> <stdexcept> <string> <vector>
    <Eigen/Core> <Eigen/Geometry> <Eigen/Sparse>)
endif()

# GCC 12 at -O1 (the sanitizer build) reports OpenMesh's property arrays (default-constructed
# vectors, in OpenMesh's headers) as maybe used uninitialised once inlined here.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(remesh.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
endif()

add_subdirectory(cli)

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

add_subdirectory(cli)

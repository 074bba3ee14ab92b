# The viewer: bsc_viewer (everything but main, also linked by the viewer tests) and the
# bsc-viewer executable. ui/ connects pipeline results to engine renderers.
file(GLOB BSC_VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM BSC_VIEWER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)

# ImGui's OpenGL3 back end, compiled here on glad's loader (see imgui_layer.h).
set(BSC_IMGUI_OPENGL3 /usr/share/doc/libimgui-dev/examples/backends/imgui_impl_opengl3.cpp)
if(NOT EXISTS ${BSC_IMGUI_OPENGL3})
  message(FATAL_ERROR "${BSC_IMGUI_OPENGL3} is missing (package libimgui-dev)")
endif()
set_source_files_properties(${BSC_IMGUI_OPENGL3} PROPERTIES
  COMPILE_DEFINITIONS IMGUI_IMPL_OPENGL_LOADER_CUSTOM
  COMPILE_OPTIONS "-include;glad/gl.h;-w"  # third-party code: its warnings are not ours
  INCLUDE_DIRECTORIES /usr/include/imgui/backends)

add_library(bsc_viewer STATIC ${BSC_VIEWER_SOURCES} ${BSC_IMGUI_OPENGL3})
bsc_unity_build(bsc_viewer)
bsc_driver_code(bsc_viewer)
target_include_directories(bsc_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bsc_viewer
  PUBLIC bsc_engine bsc_pipeline glm::glm PkgConfig::IMGUI glfw CLI11::CLI11)
target_compile_definitions(bsc_viewer PRIVATE BSC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(bsc-viewer ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
target_link_libraries(bsc-viewer PRIVATE bsc_viewer)
bsc_driver_code(bsc-viewer)

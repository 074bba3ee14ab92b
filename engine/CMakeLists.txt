# bsc_engine: OpenGL 3.3 core rendering of plain arrays (meshes, points, lines, spheres,
# cylinders, scalar fields, skinning). Knows nothing of ImGui or of the pipeline.

# GL entry points: glad 2 generates the loader into the build tree (--reproducible keeps it
# offline: without it glad tries to download the specification).
set(BSC_GLAD_DIR ${CMAKE_CURRENT_BINARY_DIR}/glad)
add_custom_command(
  OUTPUT ${BSC_GLAD_DIR}/include/glad/gl.h ${BSC_GLAD_DIR}/src/gl.c
  COMMAND ${BSC_PYTHON3} -m glad --reproducible --quiet --api gl:core=3.3
          --out-path ${BSC_GLAD_DIR} c
  COMMENT "Generating the OpenGL 3.3 core loader with glad"
  VERBATIM)
add_library(bsc_glad STATIC ${BSC_GLAD_DIR}/src/gl.c)
target_include_directories(bsc_glad SYSTEM PUBLIC ${BSC_GLAD_DIR}/include)
set_target_properties(bsc_glad PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Shaders: every file in shaders/ becomes a string in the binary, so the engine runs from
# any directory.
set(BSC_SHADER_DIR ${CMAKE_SOURCE_DIR}/shaders)
file(GLOB BSC_SHADER_FILES CONFIGURE_DEPENDS ${BSC_SHADER_DIR}/*.vert ${BSC_SHADER_DIR}/*.frag)
set(BSC_EMBEDDED_SHADERS ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${BSC_EMBEDDED_SHADERS}
  COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${BSC_SHADER_DIR} -DOUTPUT=${BSC_EMBEDDED_SHADERS}
          -P ${CMAKE_SOURCE_DIR}/cmake/EmbedShaders.cmake
  DEPENDS ${BSC_SHADER_FILES} ${CMAKE_SOURCE_DIR}/cmake/EmbedShaders.cmake
  COMMENT "Embedding the GLSL shaders"
  VERBATIM)

file(GLOB BSC_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(bsc_engine STATIC ${BSC_ENGINE_SOURCES} ${BSC_EMBEDDED_SHADERS})
bsc_unity_build(bsc_engine)
bsc_driver_code(bsc_engine)
target_include_directories(bsc_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bsc_engine
  PUBLIC bsc_glad glm::glm
  PRIVATE glfw OpenGL::EGL PkgConfig::OSMESA stb ${CMAKE_DL_LIBS})

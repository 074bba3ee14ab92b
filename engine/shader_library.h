#pragma once
// The GLSL sources of shaders/, compiled into the binary at build time
// (cmake/EmbedShaders.cmake), looked up by file name such as "mesh.vert".
#include <optional>
#include <string_view>
#include <vector>

namespace bsc::engine {

std::vector<std::string_view> shader_names();
std::optional<std::string_view> find_shader_source(std::string_view name);

}  // namespace bsc::engine

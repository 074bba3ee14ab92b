# Writes every GLSL file of SHADER_DIR into OUTPUT as a C++ raw string, looked up by file
# name through bsc::engine::shader_source (shader_library.h).
file(GLOB shaders RELATIVE ${SHADER_DIR} ${SHADER_DIR}/*.vert ${SHADER_DIR}/*.frag)
list(SORT shaders)
set(entries "")
foreach(name ${shaders})
  file(READ ${SHADER_DIR}/${name} text)
  string(FIND "${text}" ")bsc_glsl\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${name} contains the raw-string delimiter )bsc_glsl\"")
  endif()
  string(APPEND entries "    {\"${name}\", R\"bsc_glsl(${text})bsc_glsl\"},\n")
endforeach()
set(code "// Generated from shaders/ by cmake/EmbedShaders.cmake: do not edit.
#include \"shader_library.h\"

namespace bsc::engine {
namespace {
struct EmbeddedShader {
  const char* name;
  const char* text;
};
constexpr EmbeddedShader kShaders[] = {
${entries}};
}  // namespace

std::vector<std::string_view> shader_names() {
  std::vector<std::string_view> names;
  for (const auto& s : kShaders) names.emplace_back(s.name);
  return names;
}

std::optional<std::string_view> find_shader_source(std::string_view name) {
  for (const auto& s : kShaders)
    if (name == s.name) return std::string_view(s.text);
  return std::nullopt;
}

}  // namespace bsc::engine
")
file(WRITE ${OUTPUT} "${code}")

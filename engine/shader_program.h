#pragma once
// A linked GLSL program built from embedded shaders (shader_library.h), with cached
// uniform locations.
#include <glm/glm.hpp>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "gl.h"

namespace bsc::engine {

class ShaderProgram {
 public:
  // Compiles the named vertex and fragment shaders and links them. `feedback_varyings`, when
  // given, are captured by transform feedback (interleaved). Throws GlError with the
  // compiler's log, naming the file.
  ShaderProgram(std::string_view vertex, std::string_view fragment,
                const std::vector<const char*>& feedback_varyings = {});
  ~ShaderProgram();
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  GLuint id() const { return program_; }
  void use() const { glUseProgram(program_); }
  // -1 when the program has no such (active) uniform; setting it is then a no-op.
  GLint uniform(const char* name) const;
  void set(const char* name, int value) const;
  void set(const char* name, float value) const;
  void set(const char* name, const glm::vec2& value) const;
  void set(const char* name, const glm::vec3& value) const;
  void set(const char* name, const glm::vec4& value) const;
  void set(const char* name, const glm::mat4& value) const;

 private:
  GLuint program_ = 0;
  mutable std::unordered_map<std::string, GLint> locations_;
};

}  // namespace bsc::engine

#pragma once
// Owning handles of OpenGL objects (move-only; deleted with the handle). They need a
// current context when created and destroyed.
#include "gl.h"

namespace bsc::engine {

enum class GlObjectKind { Buffer, VertexArray, Texture, Framebuffer, Renderbuffer };

class GlObject {
 public:
  GlObject() = default;
  explicit GlObject(GlObjectKind kind);
  ~GlObject() { reset(); }
  GlObject(GlObject&& other) noexcept : kind_(other.kind_), id_(other.id_) { other.id_ = 0; }
  GlObject& operator=(GlObject&& other) noexcept;
  GlObject(const GlObject&) = delete;
  GlObject& operator=(const GlObject&) = delete;

  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset();

 private:
  GlObjectKind kind_ = GlObjectKind::Buffer;
  GLuint id_ = 0;
};

// Uploads `bytes` to a buffer bound to `target` (orphaning the old storage).
void upload_buffer(const GlObject& buffer, GLenum target, size_t bytes, const void* data,
                   GLenum usage = GL_STATIC_DRAW);

}  // namespace bsc::engine

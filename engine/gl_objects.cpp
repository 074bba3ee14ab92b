#include "gl_objects.h"

namespace bsc::engine {

GlObject::GlObject(GlObjectKind kind) : kind_(kind) {
  switch (kind) {
    case GlObjectKind::Buffer:
      glGenBuffers(1, &id_);
      break;
    case GlObjectKind::VertexArray:
      glGenVertexArrays(1, &id_);
      break;
    case GlObjectKind::Texture:
      glGenTextures(1, &id_);
      break;
    case GlObjectKind::Framebuffer:
      glGenFramebuffers(1, &id_);
      break;
    case GlObjectKind::Renderbuffer:
      glGenRenderbuffers(1, &id_);
      break;
  }
  if (id_ == 0) throw GlError("could not create an OpenGL object (is a context current?)");
}

GlObject& GlObject::operator=(GlObject&& other) noexcept {
  if (this != &other) {
    reset();
    kind_ = other.kind_;
    id_ = other.id_;
    other.id_ = 0;
  }
  return *this;
}

void GlObject::reset() {
  if (id_ == 0) return;
  switch (kind_) {
    case GlObjectKind::Buffer:
      glDeleteBuffers(1, &id_);
      break;
    case GlObjectKind::VertexArray:
      glDeleteVertexArrays(1, &id_);
      break;
    case GlObjectKind::Texture:
      glDeleteTextures(1, &id_);
      break;
    case GlObjectKind::Framebuffer:
      glDeleteFramebuffers(1, &id_);
      break;
    case GlObjectKind::Renderbuffer:
      glDeleteRenderbuffers(1, &id_);
      break;
  }
  id_ = 0;
}

void upload_buffer(const GlObject& buffer, GLenum target, size_t bytes, const void* data,
                   GLenum usage) {
  glBindBuffer(target, buffer.id());
  glBufferData(target, static_cast<GLsizeiptr>(bytes), data, usage);
}

}  // namespace bsc::engine

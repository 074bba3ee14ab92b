#pragma once
// Skinning matrices on the GPU for shaders/mesh.vert: a buffer texture holding three RGBA32F
// texels (the top three rows) per joint, so the joint count is not limited by uniform space.
#include <glm/glm.hpp>
#include <span>

#include "gl_objects.h"

namespace bsc::engine {

class BoneTexture {
 public:
  BoneTexture();
  // One matrix per joint taking bind-pose positions to posed positions
  // (global transform times inverse bind matrix). The bottom row is ignored.
  void set(std::span<const glm::mat4> skinning);
  int count() const { return count_; }
  void bind(int texture_unit) const;

 private:
  GlObject buffer_{GlObjectKind::Buffer};
  GlObject texture_{GlObjectKind::Texture};
  int count_ = 0;
};

}  // namespace bsc::engine

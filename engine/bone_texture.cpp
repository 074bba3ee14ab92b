#include "bone_texture.h"

#include <vector>

namespace bsc::engine {

BoneTexture::BoneTexture() {
  const float identity_rows[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  upload_buffer(buffer_, GL_TEXTURE_BUFFER, sizeof identity_rows, identity_rows, GL_DYNAMIC_DRAW);
  glBindTexture(GL_TEXTURE_BUFFER, texture_.id());
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, buffer_.id());
  glBindTexture(GL_TEXTURE_BUFFER, 0);
}

void BoneTexture::set(std::span<const glm::mat4> skinning) {
  std::vector<float> rows;
  rows.reserve(skinning.size() * 12);
  for (const glm::mat4& m : skinning)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) rows.push_back(m[c][r]);  // glm is column-major
  count_ = static_cast<int>(skinning.size());
  if (rows.empty()) rows.assign({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0});
  upload_buffer(buffer_, GL_TEXTURE_BUFFER, rows.size() * sizeof(float), rows.data(),
                GL_DYNAMIC_DRAW);
  // Re-attach: the storage was reallocated.
  glBindTexture(GL_TEXTURE_BUFFER, texture_.id());
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, buffer_.id());
  glBindTexture(GL_TEXTURE_BUFFER, 0);
}

void BoneTexture::bind(int texture_unit) const {
  glActiveTexture(GL_TEXTURE0 + texture_unit);
  glBindTexture(GL_TEXTURE_BUFFER, texture_.id());
  glActiveTexture(GL_TEXTURE0);
}

}  // namespace bsc::engine

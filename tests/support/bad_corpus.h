#pragma once
// The bad-input corpus (tests/data/bad) as the entry-point tests use it.
#include <string>
#include <vector>

namespace bsc::test {

struct BadMesh {
  const char* file;    // under tests/data/bad
  const char* phrase;  // a phrase its refusal message must hold (case-insensitive)
};

// Files that no heavy stage can use as a mesh (each is refused with exit 2).
const std::vector<BadMesh>& unusable_meshes();

// Case-insensitive substring test.
bool contains_text(const std::string& text, const std::string& phrase);

}  // namespace bsc::test

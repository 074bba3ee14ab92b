#include "bad_corpus.h"

#include <cctype>

namespace bsc::test {

const std::vector<BadMesh>& unusable_meshes() {
  static const std::vector<BadMesh> files = {
      {"empty.obj", "empty"},
      {"truncated.ply", "truncated"},
      {"truncated_ascii.ply", "truncated"},
      {"truncated_header.ply", "end_header"},
      {"truncated.off", "truncated"},
      {"truncated_binary.off", "truncated"},
      {"truncated_binary.stl", "truncated"},
      {"truncated_ascii.stl", "vert"},
      {"truncated.obj", "three coordinates"},
      {"text_garbage.obj", "no vertices"},
      {"binary_junk.obj", "no vertices"},
      {"binary_junk.off", "does not start with OFF"},
      {"binary_junk.ply", "'ply'"},
      {"binary_junk.stl", "not a valid .stl file"},
      {"binary_junk.xyz", "not a number"},
      {"solid_header_binary.stl", "no vertices"},
      {"huge_count.ply", "2000000000 vertex"},
      {"huge_count.off", "2000000000 vertices"},
      {"no_magic.off", "does not start with OFF"},
      {"nan.obj", "non-finite"},
      {"nan.ply", "non-finite"},
      {"inf.off", "non-finite"},
      {"inf.stl", "non-finite"},
      {"index_out_of_range.obj", "index"},
      {"index_out_of_range.ply", "index"},
      {"negative_index.off", "index"},
      {"non_manifold_edge.obj", "more than two faces"},
      {"inconsistent_orientation.obj", "opposite orientation"},
      {"only_vertices.obj", "no faces"},
      {"bad_number.xyz", "not a number"},
      {"a_directory.obj", "is a directory"},
      {"unknown_format.dat", "unknown mesh format"},
      // Found by the fuzzers (OpenMesh's readers hung or aborted on them).
      {"fuzz_ascii_off_hang.off", "three coordinates"},
      {"fuzz_binary_off_hang.off", "no vertices"},
      {"fuzz_obj_abort.obj", "bad face corner"},
      {"fuzz_ply_header_loop.ply", "not text"},
      {"fuzz_ply_huge_index.ply", "out of range"},
  };
  return files;
}

bool contains_text(const std::string& text, const std::string& phrase) {
  auto lower = [](std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  return lower(text).find(lower(phrase)) != std::string::npos;
}

}  // namespace bsc::test

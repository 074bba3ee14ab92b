// bsc-subdivide IN OUT ITERATIONS: Loop subdivision of a mesh (scripts/scale-check.sh makes
// its large meshes with it; they are not committed).
#include <cstdlib>
#include <iostream>

#include "errors.h"
#include "mesh_io.h"
#include "remesh.h"
#include "validation.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: bsc-subdivide IN OUT ITERATIONS\n";
    return 2;
  }
  try {
    const bsc::Mesh mesh = bsc::load_mesh(argv[1]).mesh;
    const bsc::Mesh fine = bsc::loop_subdivide(mesh, std::atoi(argv[3]));
    bsc::write_obj(argv[2], fine);
    std::cout << fine.num_vertices() << " vertices, " << fine.num_faces() << " faces\n";
  } catch (const bsc::InputError& e) {
    std::cerr << "bsc-subdivide: " << e.what() << '\n';
    return 2;
  }
  return 0;
}

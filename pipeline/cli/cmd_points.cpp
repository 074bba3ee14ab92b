// bsc points FILE [--as-points] [--out-rings FILE] [--out-mesh FILE.obj] [--out-normals FILE]
//             [--sihks FILE]: a point-set target as the method sees it: PCA normals, one-rings
// (paper 4.2), the mesh the rings agree on, and the SIHKS of the point-cloud Laplacian.
#include <iomanip>
#include <iostream>
#include <numeric>

#include "atomic_file.h"
#include "cli_support.h"
#include "commands.h"
#include "errors.h"
#include "mesh_io.h"
#include "one_rings.h"
#include "point_cloud.h"
#include "point_cloud_operators.h"
#include "sihks.h"
#include "spectrum.h"
#include "validation.h"

namespace bsc::cli {
namespace {

// The file's vertices as a point set; a file with faces needs --as-points.
Vertices load_points(const std::string& file, bool as_points) {
  RawMesh raw = read_raw_mesh(file);
  if (!raw.triangles.empty()) {
    if (!as_points)
      throw InputError(file, "has faces; pass --as-points to use its vertices as a point set");
    raw.triangles.clear();
  }
  LoadOptions options;
  options.allow_point_set = true;
  const LoadedMesh loaded = clean_mesh(raw, file, options);
  if (loaded.mesh.num_vertices() < 4) throw InputError(file, "a point set needs at least 4 points");
  return loaded.mesh.V;
}

struct PointsOptions {
  std::string file, rings, mesh, normals, sihks;
  bool as_points = false;
  int eigenpairs = 100;
  double size = PointCloudOptions{}.size;
};

int points_command(const PointsOptions& o) {
  const Vertices P = load_points(o.file, o.as_points);
  PointCloudOptions po;
  po.size = o.size;
  const PointCloud cloud = point_cloud(P, po);
  const OneRings rings = one_rings(cloud);
  const RingTriangles soup = ring_triangles(rings);
  const Faces F = ring_mesh(soup, cloud.P);
  const RingMeshStats s = ring_mesh_stats(cloud.num_points(), F);
  const int n = cloud.num_points();
  const int closed = static_cast<int>(std::accumulate(rings.closed.begin(), rings.closed.end(), 0));
  std::cout << o.file << '\n'
            << "  points             " << n << '\n'
            << "  neighbours k       " << cloud.knn.k << '\n'
            << "  outward normals    " << std::setprecision(4)
            << 100 * outward_fraction(cloud.P, cloud.normals) << " % (away from the centroid)\n"
            << "  closed rings       " << closed << " (" << 100.0 * closed / n << " %), mean size "
            << static_cast<double>(rings.neighbors.size()) / n << '\n'
            << "  ring triangles     " << soup.num_faces() << '\n'
            << "  ring mesh          " << s.faces << " faces, " << s.covered_points
            << " points covered, " << s.boundary_edges << " boundary edges, "
            << s.non_manifold_edges << " non-manifold, " << s.misoriented_edges << " misoriented, "
            << s.components << " components, chi " << s.euler_characteristic << '\n';
  if (!o.rings.empty()) {
    std::string text;
    for (int i = 0; i < n; ++i) {
      text += rings.closed[i] ? "closed" : "open";
      for (int a = 0; a < rings.size(i); ++a) text += ' ' + std::to_string(rings.ring(i)[a]);
      text.push_back('\n');
    }
    write_text_file_atomically(o.rings, text);
  }
  if (!o.mesh.empty()) write_obj(o.mesh, Mesh{cloud.P, F});
  if (!o.normals.empty()) {
    std::string text;
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < 6; ++c) {
        if (c) text.push_back(' ');
        append_number(text, c < 3 ? cloud.P(i, c) : cloud.normals(i, c - 3));
      }
      text.push_back('\n');
    }
    write_text_file_atomically(o.normals, text);
  }
  if (!o.sihks.empty()) {
    const MeshOperators ops = point_cloud_operators(cloud, rings);
    const Spectrum spectrum = laplace_spectrum(ops, o.eigenpairs);
    const Eigen::MatrixXd d = scale_invariant_hks(spectrum);
    std::string text;
    for (int i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < d.cols(); ++j) {
        if (j) text.push_back(' ');
        append_number(text, d(i, j));
      }
      text.push_back('\n');
    }
    write_text_file_atomically(o.sihks, text);
    std::cout << "  eigenvalues        " << spectrum.size() << ", lambda_1 " << spectrum.values[1]
              << ", negative weights " << 100 * negative_weight_fraction(ops.L) << " %\n";
  }
  return 0;
}

void add_points_command(CLI::App& app, CommandRun& run) {
  auto* cmd = app.add_subcommand(
      "points", "Normals, one-rings, ring mesh and SIHKS of a point set (a target without faces)");
  auto opts = std::make_shared<PointsOptions>();
  cmd->add_option("FILE", opts->file, "Point set (.xyz) or, with --as-points, any mesh file")
      ->required();
  cmd->add_flag("--as-points", opts->as_points, "Take a mesh file's vertices and drop its faces");
  cmd->add_option("--out-rings", opts->rings,
                  "Text file: line i is point i's ring, 'closed' or 'open' then its neighbours "
                  "(0-based) counter-clockwise about the outward normal");
  cmd->add_option("--out-mesh", opts->mesh, "OBJ of the mesh reconstructed from the rings");
  cmd->add_option("--out-normals", opts->normals,
                  "Text file: line i is 'x y z nx ny nz' of point i");
  cmd->add_option("--sihks", opts->sihks,
                  "Text file: line i is point i's scale-invariant heat kernel signature");
  cmd->add_option("--eigenpairs", opts->eigenpairs, "Laplace-Beltrami eigenpairs for --sihks")
      ->check(CLI::Range(2, 2000))
      ->capture_default_str();
  cmd->add_option("--size", opts->size, "Neighbours k = size x points, clamped to [8, 30]")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->callback([&run, opts] {
    run = [opts] {
      try {
        return points_command(*opts);
      } catch (const std::invalid_argument& e) {  // points that span no surface
        throw InputError(opts->file, e.what());
      }
    };
  });
}

}  // namespace

BSC_REGISTER_COMMAND(45, add_points_command);

}  // namespace bsc::cli

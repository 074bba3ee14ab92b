// bsc geodesic MESH --from V [--method fmm|heat] --out FILE: geodesic distance from one
// vertex (a file vertex index, 0-based) to every vertex.
#include <algorithm>
#include <iostream>
#include <limits>
#include <map>

#include "atomic_file.h"
#include "cli_support.h"
#include "commands.h"
#include "errors.h"
#include "geodesics.h"
#include "validation.h"

namespace bsc::cli {
namespace {

void add_geodesic_command(CLI::App& app, CommandRun& run) {
  auto* cmd =
      app.add_subcommand("geodesic", "Write the geodesic distance from one vertex to every vertex");
  struct Options {
    std::string mesh, out;
    long long from = -1;
    GeodesicMethod method = GeodesicMethod::FastMarching;
  };
  auto opts = std::make_shared<Options>();
  cmd->add_option("MESH", opts->mesh, "Mesh file")->required();
  cmd->add_option("--from", opts->from, "Source vertex: its 0-based index in the file")->required();
  const std::map<std::string, GeodesicMethod> methods{{"fmm", GeodesicMethod::FastMarching},
                                                      {"heat", GeodesicMethod::Heat}};
  cmd->add_option("--method", opts->method, "fmm (fast marching, default) or heat (heat method)")
      ->transform(CLI::CheckedTransformer(methods, CLI::ignore_case));
  cmd->add_option("--out", opts->out, "Output text file: line i holds file vertex i's distance")
      ->required();
  cmd->callback([&run, opts] {
    run = [opts] {
      const LoadedMesh loaded = load_mesh(opts->mesh);
      const Mesh& m = loaded.mesh;
      if (m.is_point_set()) throw InputError(opts->mesh, "has no faces; geodesics need a surface");
      const int file_vertices = loaded.file_vertices;
      if (opts->from < 0 || opts->from >= file_vertices)
        throw InputError(
            opts->mesh, "--from " + std::to_string(opts->from) + " is not a vertex (the file has " +
                            std::to_string(file_vertices) + " vertices, numbered from 0)");
      std::vector<int> row(file_vertices, -1);
      for (size_t i = 0; i < loaded.file_index.size(); ++i)
        row[loaded.file_index[i]] = static_cast<int>(i);
      const int source = row[static_cast<int>(opts->from)];
      if (source < 0)
        throw InputError(
            opts->mesh,
            "--from " + std::to_string(opts->from) +
                " is not on the mesh that is kept (unreferenced, or outside the largest "
                "connected component)");
      const Eigen::VectorXd d = geodesic_distance(m.V, m.F, {source}, opts->method);
      // Dropped file vertices are unreachable: "inf" (what to_chars writes for infinity).
      std::string text;
      text.reserve(static_cast<size_t>(file_vertices) * 14);
      for (int v = 0; v < file_vertices; ++v) {
        append_number(text, row[v] < 0 ? std::numeric_limits<double>::infinity() : d[row[v]]);
        text.push_back('\n');
      }
      write_text_file_atomically(opts->out, text);
      return 0;
    };
  });
}

}  // namespace

BSC_REGISTER_COMMAND(41, add_geodesic_command);

}  // namespace bsc::cli

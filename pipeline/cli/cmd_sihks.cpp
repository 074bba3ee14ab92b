// bsc sihks MESH --out FILE: the scale-invariant heat kernel signature of every vertex.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include "atomic_file.h"
#include "cli_support.h"
#include "commands.h"
#include "errors.h"
#include "sihks.h"
#include "spectrum.h"
#include "validation.h"

namespace bsc::cli {
namespace {

void add_sihks_command(CLI::App& app, CommandRun& run) {
  auto* cmd = app.add_subcommand(
      "sihks",
      "Write each vertex's scale-invariant heat kernel signature (one line per file vertex)");
  struct Options {
    std::string mesh, out;
    int eigenpairs = 100;
    int frequencies = 16;
  };
  auto opts = std::make_shared<Options>();
  cmd->add_option("MESH", opts->mesh, "Mesh file")->required();
  cmd->add_option("--out", opts->out, "Output text file: line i holds file vertex i's descriptor")
      ->required();
  cmd->add_option("--eigenpairs", opts->eigenpairs, "Laplace-Beltrami eigenpairs to use")
      ->check(CLI::Range(2, 2000))
      ->capture_default_str();
  cmd->add_option("--frequencies", opts->frequencies, "Descriptor length (|DFT| bins kept)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->callback([&run, opts] {
    run = [opts] {
      const LoadedMesh loaded = load_mesh(opts->mesh);
      const Mesh& m = loaded.mesh;
      if (m.is_point_set())
        throw InputError(opts->mesh, "has no faces; the descriptor needs a surface");
      const Spectrum spectrum = laplace_spectrum(m.V, m.F, opts->eigenpairs);
      SihksOptions so;
      so.frequencies = opts->frequencies;
      const Eigen::MatrixXd descriptor = scale_invariant_hks(spectrum, so);
      // One line per vertex of the file; vertices the loader dropped (unreferenced, or in
      // a smaller component) get "nan" values.
      const int file_vertices = loaded.file_vertices;
      std::vector<int> row(file_vertices, -1);
      for (size_t i = 0; i < loaded.file_index.size(); ++i)
        row[loaded.file_index[i]] = static_cast<int>(i);
      std::string text;
      text.reserve(static_cast<size_t>(file_vertices) * descriptor.cols() * 16);
      for (int v = 0; v < file_vertices; ++v) {
        for (Eigen::Index j = 0; j < descriptor.cols(); ++j) {
          if (j) text.push_back(' ');
          if (row[v] < 0)
            text += "nan";
          else
            append_number(text, descriptor(row[v], j));
        }
        text.push_back('\n');
      }
      write_text_file_atomically(opts->out, text);
      if (static_cast<int>(loaded.file_index.size()) < file_vertices)
        std::cerr << "bsc sihks: " << file_vertices - static_cast<int>(loaded.file_index.size())
                  << " vertices outside the mesh's largest component are written as nan\n";
      return 0;
    };
  });
}

}  // namespace

BSC_REGISTER_COMMAND(40, add_sihks_command);

}  // namespace bsc::cli

// bsc info MESH...: counts, extent, topology and every validation finding.
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "errors.h"
#include "validation.h"

namespace bsc::cli {
namespace {

nlohmann::json report_json(const MeshReport& r) {
  nlohmann::json j;
  j["file"] = r.file;
  const auto& s = r.stats;
  j["vertices"] = s.vertices;
  j["faces"] = s.faces;
  j["bounding_box"] = {{"min", {s.box.min.x(), s.box.min.y(), s.box.min.z()}},
                       {"max", {s.box.max.x(), s.box.max.y(), s.box.max.z()}}};
  j["area"] = s.area;
  j["components"] = s.components;
  j["genus"] = s.genus ? nlohmann::json(*s.genus) : nlohmann::json(nullptr);
  j["boundary_loops"] = s.boundary_loops;
  j["closed"] = s.closed;
  j["manifold"] = s.manifold;
  j["valid"] = !r.has_errors();
  auto& findings = j["findings"] = nlohmann::json::array();
  for (const auto& f : r.findings)
    findings.push_back({{"code", f.code}, {"severity", to_string(f.severity)}, {"count", f.count},
                        {"message", f.message}});
  return j;
}

void print_report(const MeshReport& r) {
  const auto& s = r.stats;
  std::cout << r.file << '\n' << std::setprecision(6);
  std::cout << "  vertices        " << s.vertices << '\n';
  std::cout << "  faces           " << s.faces << '\n';
  std::cout << "  bounding box    [" << s.box.min.x() << ", " << s.box.min.y() << ", " << s.box.min.z()
            << "] .. [" << s.box.max.x() << ", " << s.box.max.y() << ", " << s.box.max.z() << "]\n";
  std::cout << "  extent          " << s.box.extent().x() << " x " << s.box.extent().y() << " x "
            << s.box.extent().z() << " (diagonal " << s.box.diagonal() << ")\n";
  std::cout << "  area            " << s.area << '\n';
  std::cout << "  components      " << s.components << '\n';
  std::cout << "  genus           " << (s.genus ? std::to_string(*s.genus) : std::string("n/a (not a manifold)")) << '\n';
  std::cout << "  boundary loops  " << s.boundary_loops << (s.closed ? " (closed)" : "") << '\n';
  if (r.findings.empty()) {
    std::cout << "  findings        none\n";
  } else {
    std::cout << "  findings\n";
    for (const auto& f : r.findings)
      std::cout << "    " << std::left << std::setw(8) << to_string(f.severity) << std::right << f.message
                << " [" << f.code << "]\n";
  }
}

void add_info_command(CLI::App& app, CommandRun& run) {
  auto* cmd = app.add_subcommand("info", "Print counts, extent, topology and validation findings of meshes");
  struct Options {
    std::vector<std::string> files;
    bool json = false;
  };
  auto opts = std::make_shared<Options>();
  cmd->add_option("MESH", opts->files, "Mesh files (.obj .off .ply .stl .xyz)")->required();
  cmd->add_flag("--json", opts->json, "Machine-readable output on stdout");
  cmd->callback([&run, opts] {
    run = [opts] {
      int exit_code = 0;
      nlohmann::json all = nlohmann::json::array();
      for (const auto& file : opts->files) {
        MeshReport report;
        try {
          report = inspect_mesh(read_raw_mesh(file), file);
        } catch (const InputError& e) {
          report.file = file;
          report.findings.push_back({"unreadable", Severity::Error, 0, e.problem()});
        }
        if (report.has_errors()) {
          exit_code = 2;
          std::cerr << "bsc info: " << report.first_error() << '\n';
        }
        if (opts->json) all.push_back(report_json(report));
        else print_report(report);
      }
      if (opts->json) std::cout << nlohmann::json{{"files", all}}.dump(2) << '\n';
      return exit_code;
    };
  });
}

}  // namespace

BSC_REGISTER_COMMAND(10, add_info_command);

}  // namespace bsc::cli

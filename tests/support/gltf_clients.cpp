#include "gltf_clients.h"

#include <chrono>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "test_support.h"

namespace bsc::test {
namespace {

std::filesystem::path gltf_tools_dir() { return source_dir() / "tests" / "gltf"; }

bool command_exists(const std::string& name) {
  return run_command("sh -c " + shell_quote("command -v " + name), 30).exit_code == 0;
}

std::string tail(const std::string& text, size_t n = 2000) {
  return text.size() <= n ? text : "..." + text.substr(text.size() - n);
}

}  // namespace

std::optional<std::string> gltf_validator_unavailable() {
  if (!command_exists("node")) return "node is not installed (scripts/install-deps.sh installs it)";
  if (!std::filesystem::exists(gltf_tools_dir() / "node_modules" / "gltf-validator" /
                               "package.json"))
    return "the gltf-validator npm package is not installed in tests/gltf (run "
           "scripts/install-node-tools.sh)";
  return std::nullopt;
}

std::optional<std::string> blender_unavailable() {
  static const std::optional<std::string> reason = []() -> std::optional<std::string> {
    if (!command_exists("blender"))
      return "blender is not installed (scripts/install-deps.sh installs it)";
    const auto r = run_command(
        "blender -b --factory-startup --python-expr " + shell_quote("import numpy"), 120);
    if (r.exit_code != 0 || r.out.find("Error") != std::string::npos)
      return "blender cannot import numpy (install python3-numpy): " + tail(r.out + r.err, 300);
    return std::nullopt;
  }();
  return reason;
}

ValidatorReport run_gltf_validator(const std::filesystem::path& file) {
  const auto r = run_command("node " + shell_quote((gltf_tools_dir() / "validate.js").string()) +
                                 " --json " + shell_quote(file.string()),
                             300);
  if (r.exit_code != 0 && r.exit_code != 1)
    throw std::runtime_error("the glTF validator failed on " + file.string() + ": " +
                             tail(r.err + r.out));
  const auto json = nlohmann::json::parse(r.out);
  const auto& issues = json.at("issues");
  ValidatorReport report;
  report.errors = issues.at("numErrors");
  report.warnings = issues.at("numWarnings");
  report.infos = issues.at("numInfos");
  report.hints = issues.at("numHints");
  std::ostringstream summary;
  summary << report.errors << " errors, " << report.warnings << " warnings, " << report.infos
          << " infos, " << report.hints << " hints";
  report.summary = summary.str();
  static const char* severity[] = {"error", "warning", "info", "hint"};
  for (const auto& m : issues.at("messages")) {
    const int s = m.value("severity", 0);
    report.issues += std::string(s >= 0 && s < 4 ? severity[s] : "?") + " " + m.value("code", "") +
                     " " + m.value("pointer", "") + ": " + m.value("message", "") + "\n";
  }
  return report;
}

BlenderReport run_blender_check(const std::filesystem::path& file,
                                const std::vector<double>& times) {
  TempDir dir;
  const auto out = dir / "blender.json";
  std::ostringstream list;
  list.precision(17);
  for (size_t i = 0; i < times.size(); ++i) list << (i ? "," : "") << times[i];
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_command("blender -b --factory-startup --python " +
                                 shell_quote((gltf_tools_dir() / "blender_check.py").string()) +
                                 " -- " + shell_quote(std::filesystem::absolute(file).string()) +
                                 " " + shell_quote(out.string()) + " " + shell_quote(list.str()),
                             600);
  BlenderReport report;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!std::filesystem::exists(out))
    throw std::runtime_error("blender wrote no report for " + file.string() + " (exit " +
                             std::to_string(r.exit_code) + "): " + tail(r.out + r.err));
  const auto json = nlohmann::json::parse(read_text(out));
  if (!json.value("ok", false))
    throw std::runtime_error("blender could not import " + file.string() + ": " +
                             json.value("error", std::string("?")) + "\n" + tail(r.out + r.err));
  report.armatures = json.value("armatures", 0);
  report.meshes = json.value("meshes", 0);
  report.vertices = json.value("vertices", 0);
  report.scene_fps = json.value("scene_fps", 0.0);
  auto vec = [](const nlohmann::json& a) { return Eigen::Vector3d(a.at(0), a.at(1), a.at(2)); };
  for (const auto& b : json.value("bones", nlohmann::json::array()))
    report.bones.push_back({b.at("name"),
                            b.at("parent").is_null() ? "" : b.at("parent").get<std::string>(),
                            vec(b.at("head")), vec(b.at("tail"))});
  if (json.contains("action")) {
    const auto& a = json.at("action");
    report.has_action = true;
    report.frame_start = a.at("frame_range").at(0);
    report.frame_end = a.at("frame_range").at(1);
    report.curves = a.at("curves");
    report.keys_min = a.at("keys_min");
    report.keys_max = a.at("keys_max");
  }
  for (const auto& p : json.at("positions")) {
    report.times.push_back(p.at("time"));
    const auto& xyz = p.at("xyz");
    Vertices V(static_cast<Eigen::Index>(xyz.size() / 3), 3);
    for (Eigen::Index i = 0; i < V.rows(); ++i)
      for (int c = 0; c < 3; ++c) V(i, c) = xyz[3 * i + c].get<double>();
    report.positions.push_back(std::move(V));
  }
  return report;
}

Eigen::Vector3d gltf_to_blender(const Eigen::Vector3d& p) { return {p.x(), -p.z(), p.y()}; }

std::vector<int> check_frames(const Rig& rig) {
  const int K = static_cast<int>(rig.frames.size());
  if (K == 0) return {};
  std::vector<int> frames{0, K / 2, K - 1};
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  return frames;
}

std::vector<double> blender_deviation(const Rig& rig, const std::vector<int>& frames,
                                      const BlenderReport& report) {
  if (report.positions.size() != frames.size())
    throw std::runtime_error("blender evaluated a different number of frames");
  const double diagonal = bounding_box(rig.bind_mesh.V).diagonal();
  std::vector<double> deviation;
  for (size_t f = 0; f < frames.size(); ++f) {
    const Vertices expected = skin_vertices(rig, rig.frames[frames[f]].global);
    const Vertices& got = report.positions[f];
    if (got.rows() != expected.rows())
      throw std::runtime_error("blender has " + std::to_string(got.rows()) + " vertices, the rig " +
                               std::to_string(expected.rows()));
    double worst = 0;
    for (Eigen::Index i = 0; i < got.rows(); ++i)
      worst = std::max(
          worst, (gltf_to_blender(expected.row(i).transpose()) - got.row(i).transpose()).norm());
    deviation.push_back(worst / diagonal);
  }
  return deviation;
}

}  // namespace bsc::test

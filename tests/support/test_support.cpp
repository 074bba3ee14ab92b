#include "test_support.h"

#include <sys/wait.h>

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

namespace bsc::test {

std::optional<std::filesystem::path> shared_data(const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(BSC_SHARED_DIR) / "data" / relative;
  if (std::filesystem::exists(p)) return p;
  return std::nullopt;
}

std::filesystem::path test_data(const std::string& relative) {
  return std::filesystem::path(BSC_TEST_DATA_DIR) / relative;
}

std::filesystem::path source_dir() { return BSC_SOURCE_DIR; }

namespace {
Mesh from_lists(const std::vector<Eigen::Vector3d>& v, const std::vector<Eigen::Vector3i>& f) {
  Mesh m;
  m.V.resize(v.size(), 3);
  for (size_t i = 0; i < v.size(); ++i) m.V.row(i) = v[i].transpose();
  m.F.resize(f.size(), 3);
  for (size_t i = 0; i < f.size(); ++i) m.F.row(i) = f[i].transpose();
  return m;
}
}  // namespace

Mesh icosphere(int subdivisions, double radius) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0},   {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t},   {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1},   {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : v) p.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return midpoint[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> next;
    for (const auto& tri : f) {
      const int a = mid(tri[0], tri[1]), b = mid(tri[1], tri[2]), c = mid(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    f = std::move(next);
  }
  for (auto& p : v) p *= radius;
  return from_lists(v, f);
}

Mesh uv_sphere(int rings, int segments, double radius) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  v.push_back({0, radius, 0});
  for (int r = 1; r < rings; ++r) {
    const double theta = M_PI * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      v.push_back(radius * Eigen::Vector3d(std::sin(theta) * std::cos(phi), std::cos(theta),
                                           -std::sin(theta) * std::sin(phi)));
    }
  }
  v.push_back({0, -radius, 0});
  const int south = static_cast<int>(v.size()) - 1;
  auto ring = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) f.push_back({0, ring(1, s), ring(1, s + 1)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      f.push_back({ring(r, s), ring(r + 1, s), ring(r + 1, s + 1)});
      f.push_back({ring(r, s), ring(r + 1, s + 1), ring(r, s + 1)});
    }
  for (int s = 0; s < segments; ++s) f.push_back({south, ring(rings - 1, s + 1), ring(rings - 1, s)});
  return from_lists(v, f);
}

Mesh torus(int rings, int segments, double R, double r) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i < rings; ++i) {
    const double u = 2 * M_PI * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double w = 2 * M_PI * j / segments;
      v.push_back({(R + r * std::cos(w)) * std::cos(u), r * std::sin(w), (R + r * std::cos(w)) * std::sin(u)});
    }
  }
  auto id = [&](int i, int j) { return (i % rings) * segments + (j % segments); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      f.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      f.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    }
  Mesh m = from_lists(v, f);
  if (signed_volume(m.V, m.F) < 0) m.F.col(1).swap(m.F.col(2));
  return m;
}

Mesh capsule(double length, double radius, int rings, int segments) {
  // Hemisphere caps of `rings` rings each plus a cylinder of matching ring spacing.
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  std::vector<double> ys, rs;
  for (int k = 1; k <= rings; ++k) {  // bottom cap, from the pole up
    const double a = M_PI / 2 * k / rings;
    ys.push_back(-radius * std::cos(a));
    rs.push_back(radius * std::sin(a));
  }
  const int body = std::max(1, static_cast<int>(std::round(length / (M_PI / 2 * radius / rings))));
  for (int k = 1; k < body; ++k) {
    ys.push_back(length * k / body);
    rs.push_back(radius);
  }
  for (int k = rings; k >= 1; --k) {
    const double a = M_PI / 2 * k / rings;
    ys.push_back(length + radius * std::cos(a));
    rs.push_back(radius * std::sin(a));
  }
  // Fix the two equator rings to the cylinder's ends.
  v.push_back({0, -radius, 0});
  for (size_t r = 0; r < ys.size(); ++r)
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      v.push_back({rs[r] * std::cos(phi), ys[r], -rs[r] * std::sin(phi)});
    }
  v.push_back({0, length + radius, 0});
  const int top = static_cast<int>(v.size()) - 1;
  const int nr = static_cast<int>(ys.size());
  auto id = [&](int r, int s) { return 1 + r * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) f.push_back({0, id(0, s + 1), id(0, s)});
  for (int r = 0; r + 1 < nr; ++r)
    for (int s = 0; s < segments; ++s) {
      f.push_back({id(r, s), id(r, s + 1), id(r + 1, s + 1)});
      f.push_back({id(r, s), id(r + 1, s + 1), id(r + 1, s)});
    }
  for (int s = 0; s < segments; ++s) f.push_back({top, id(nr - 1, s), id(nr - 1, s + 1)});
  Mesh m = from_lists(v, f);
  if (signed_volume(m.V, m.F) < 0) m.F.col(1).swap(m.F.col(2));
  return m;
}

Mesh grid(int n, double size, bool jitter) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  const double h = size / n;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      Eigen::Vector3d p(i * h, j * h, 0);
      if (jitter && i > 0 && j > 0 && i < n && j < n) p += Eigen::Vector3d(u(rng) * h, u(rng) * h, 0);
      v.push_back(p);
    }
  auto id = [&](int i, int j) { return i * (n + 1) + j; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return from_lists(v, f);
}

Mesh cube() {
  std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                    {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  std::vector<Eigen::Vector3i> f = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                                    {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  return from_lists(v, f);
}

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "bsc-test-XXXXXX").string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::permissions(path_, std::filesystem::perms::owner_all, ec);
  std::filesystem::remove_all(path_, ec);
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

CommandResult run_command(const std::string& command, int timeout_seconds) {
  TempDir dir;
  const auto out = dir / "stdout", err = dir / "stderr";
  const std::string full = "timeout " + std::to_string(timeout_seconds) + " " + command + " >" +
                           shell_quote(out.string()) + " 2>" + shell_quote(err.string());
  const int status = std::system(full.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

CommandResult run_bsc(const std::vector<std::string>& arguments, int timeout_seconds) {
  std::string command = shell_quote(BSC_CLI_PATH);
  for (const auto& a : arguments) {
    command += ' ';  // not " " + ...: GCC 12 warns falsely (-Wrestrict) on that
    command += shell_quote(a);
  }
  return run_command(command, timeout_seconds);
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::vector<std::string>> read_rows(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::vector<std::string> row;
    for (std::string f; fields >> f;) row.push_back(f);
    rows.push_back(row);
  }
  return rows;
}

Mesh cut_hole(const Mesh& mesh, const Eigen::Vector3d& centre, double radius) {
  std::vector<char> removed(mesh.num_vertices(), 0);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    removed[v] = (mesh.V.row(v).transpose() - centre).norm() < radius;
  std::vector<Eigen::RowVector3i> kept;
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (!removed[mesh.F(f, 0)] && !removed[mesh.F(f, 1)] && !removed[mesh.F(f, 2)])
      kept.push_back(mesh.F.row(f));
  std::vector<int> index(mesh.num_vertices(), -1);
  std::vector<char> used(mesh.num_vertices(), 0);
  for (const auto& f : kept)
    for (int c = 0; c < 3; ++c) used[f[c]] = 1;
  Mesh out;
  int n = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (used[v]) index[v] = n++;
  out.V.resize(n, 3);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (used[v]) out.V.row(index[v]) = mesh.V.row(v);
  out.F.resize(static_cast<int>(kept.size()), 3);
  for (size_t f = 0; f < kept.size(); ++f)
    for (int c = 0; c < 3; ++c) out.F(f, c) = index[kept[f][c]];
  return out;
}

nlohmann::json rig_and_evaluate(const std::filesystem::path& source,
                                const std::filesystem::path& frames,
                                const std::filesystem::path& truth,
                                const std::filesystem::path& out,
                                const std::vector<std::string>& rig_options) {
  std::vector<std::string> arguments = {"rig",      "--quiet",       "--source", source.string(),
                                        "--frames", frames.string(), "--out",    out.string()};
  arguments.insert(arguments.end(), rig_options.begin(), rig_options.end());
  const auto r = run_bsc(arguments, 600);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto e = run_bsc({"eval-rig", out.string(), "--json", "--truth", truth.string()}, 300);
  EXPECT_EQ(e.exit_code, 0) << e.err;
  return e.exit_code == 0 ? nlohmann::json::parse(e.out) : nlohmann::json::object();
}

}  // namespace bsc::test

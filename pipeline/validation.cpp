#include "validation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include "errors.h"
#include "topology.h"

namespace bsc {
namespace {

std::string plural(int n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// Faces that repeat a vertex or span (almost) no area, relative to the mesh's size.
bool is_degenerate(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   double area_floor) {
  return 0.5 * (b - a).cross(c - a).norm() <= area_floor;
}

struct Analysis {
  std::vector<Finding> findings;
  MeshStats stats;
  // Per-face verdicts used by cleaning.
  std::vector<char> face_degenerate, face_duplicate;
  bool bad_coordinates = false, bad_indices = false;
};

void add(Analysis& a, const char* code, Severity severity, int count, std::string message) {
  a.findings.push_back({code, severity, count, std::move(message)});
}

// The fan of every corner (face f, corner k at 3 f + k): corners around a vertex joined
// across shared manifold edges. More than one fan at a vertex makes it a bow-tie.
std::vector<int> corner_fans(const Faces& F, const std::vector<EdgeUse>& edges) {
  DisjointSets corners(3 * static_cast<int>(F.rows()));
  auto corner_of = [&](int f, int v) {
    for (int k = 0; k < 3; ++k)
      if (F(f, k) == v) return 3 * f + k;
    return -1;
  };
  for (const auto& e : edges) {
    if (e.faces != 2) continue;
    for (int v : {e.a, e.b}) corners.unite(corner_of(e.first_face, v), corner_of(e.second_face, v));
  }
  std::vector<int> fan(3 * F.rows());
  for (int c = 0; c < 3 * static_cast<int>(F.rows()); ++c) fan[c] = corners.find(c);
  return fan;
}

// Topology findings and statistics of a mesh whose indices are valid.
void analyse_topology(const Vertices& V, const Faces& F, Analysis& a) {
  const int n = static_cast<int>(V.rows());
  const auto edges = edge_uses(F);
  int non_manifold_edges = 0, misoriented_edges = 0, boundary_edges = 0;
  for (const auto& e : edges) {
    if (e.faces > 2) ++non_manifold_edges;
    else if (e.faces == 2 && e.forward != 1) ++misoriented_edges;
    else if (e.faces == 1) ++boundary_edges;
  }

  const std::vector<int> fan = corner_fans(F, edges);
  std::vector<int> fans_root(n, -1);
  std::vector<char> vertex_non_manifold(n, 0);
  std::vector<char> used(n, 0);
  for (int f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      used[v] = 1;
      const int root = fan[3 * f + k];
      if (fans_root[v] < 0) fans_root[v] = root;
      else if (fans_root[v] != root) vertex_non_manifold[v] = 1;
    }
  }
  // A vertex on a non-manifold edge is already reported with that edge.
  for (const auto& e : edges) {
    if (e.faces > 2) vertex_non_manifold[e.a] = vertex_non_manifold[e.b] = 0;
  }
  const int non_manifold_vertices =
      static_cast<int>(std::count(vertex_non_manifold.begin(), vertex_non_manifold.end(), 1));
  const int unreferenced = static_cast<int>(std::count(used.begin(), used.end(), 0));

  if (non_manifold_edges)
    add(a, "non_manifold_edge", Severity::Error, non_manifold_edges,
        plural(non_manifold_edges, "edge is", "edges are") + " shared by more than two faces");
  if (misoriented_edges)
    add(a, "inconsistent_orientation", Severity::Error, misoriented_edges,
        plural(misoriented_edges, "edge joins faces", "edges join faces") +
            " of opposite orientation");
  if (non_manifold_vertices)
    add(a, "non_manifold_vertex", Severity::Error, non_manifold_vertices,
        plural(non_manifold_vertices, "vertex joins", "vertices join") +
            " separate fans of faces (bow-tie)");
  if (unreferenced && F.rows() > 0)
    add(a, "unreferenced_vertices", Severity::Warning, unreferenced,
        plural(unreferenced, "vertex is", "vertices are") + " in no face (dropped)");

  // Components over faces; isolated vertices are not components of the surface.
  std::vector<int> label;
  connected_components(n, F, label);
  std::map<int, int> component_faces;
  for (int f = 0; f < F.rows(); ++f) ++component_faces[label[F(f, 0)]];
  a.stats.components = static_cast<int>(component_faces.size());
  if (a.stats.components > 1)
    add(a, "multiple_components", Severity::Warning, a.stats.components,
        "the surface has " + std::to_string(a.stats.components) +
            " connected components (the largest is kept)");

  a.stats.manifold = non_manifold_edges == 0 && non_manifold_vertices == 0;
  if (!a.stats.manifold) return;

  // Boundary loops: components of the boundary-edge graph (each a cycle on a manifold).
  DisjointSets boundary(n);
  std::set<int> boundary_vertices;
  for (const auto& e : edges) {
    if (e.faces != 1) continue;
    boundary.unite(e.a, e.b);
    boundary_vertices.insert(e.a);
    boundary_vertices.insert(e.b);
  }
  std::set<int> loops;
  for (int v : boundary_vertices) loops.insert(boundary.find(v));
  a.stats.boundary_loops = static_cast<int>(loops.size());
  a.stats.closed = boundary_edges == 0;
  if (!a.stats.closed)
    add(a, "boundary", Severity::Info, a.stats.boundary_loops,
        "the surface is open: " + plural(a.stats.boundary_loops, "boundary loop", "boundary loops") +
            " (holes are allowed)");

  // Euler characteristic per component: chi = V - E + F = 2 - 2g - b.
  std::map<int, long> chi;
  std::map<int, int> comp_loops;
  for (int v = 0; v < n; ++v)
    if (used[v]) ++chi[label[v]];
  for (const auto& e : edges) --chi[label[e.a]];
  for (int f = 0; f < F.rows(); ++f) ++chi[label[F(f, 0)]];
  for (int r : loops) ++comp_loops[label[r]];
  int genus = 0;
  for (const auto& [comp, c] : chi) genus += static_cast<int>((2 - c - comp_loops[comp]) / 2);
  a.stats.genus = genus;
}

Analysis analyse(const RawMesh& raw) {
  Analysis a;
  const int n = static_cast<int>(raw.points.size());
  const int m = static_cast<int>(raw.triangles.size());
  a.stats.vertices = n;
  a.stats.faces = m;
  if (n == 0) {
    add(a, "empty", Severity::Error, 0, "the file holds no vertices");
    return a;
  }
  int non_finite = 0;
  for (const auto& p : raw.points)
    if (!p.allFinite()) ++non_finite;
  if (non_finite) {
    a.bad_coordinates = true;
    add(a, "non_finite_coordinates", Severity::Error, non_finite,
        plural(non_finite, "vertex has", "vertices have") + " non-finite coordinates (NaN or Inf)");
  }
  int bad_index = 0;
  for (const auto& t : raw.triangles)
    for (int v : t)
      if (v < 0 || v >= n) {
        ++bad_index;
        break;
      }
  if (bad_index) {
    a.bad_indices = true;
    add(a, "index_out_of_range", Severity::Error, bad_index,
        plural(bad_index, "face refers", "faces refer") + " to a vertex index outside 0.." +
            std::to_string(n - 1));
  }
  if (raw.short_faces)
    add(a, "short_faces", Severity::Warning, raw.short_faces,
        plural(raw.short_faces, "face has", "faces have") + " fewer than 3 corners (ignored)");
  if (raw.polygons_triangulated)
    add(a, "polygons", Severity::Info, raw.polygons_triangulated,
        plural(raw.polygons_triangulated, "polygon was", "polygons were") + " split into triangles");
  if (m == 0) {
    add(a, "no_faces", Severity::Error, 0, "the file holds vertices but no faces (a point set)");
  }
  if (a.bad_coordinates) {
    a.stats.box = BoundingBox{};
    return a;
  }

  Vertices V(n, 3);
  for (int i = 0; i < n; ++i) V.row(i) = raw.points[i].transpose();
  a.stats.box = bounding_box(V);
  if (a.bad_indices || m == 0) return a;

  Faces F(m, 3);
  for (int f = 0; f < m; ++f) F.row(f) << raw.triangles[f][0], raw.triangles[f][1], raw.triangles[f][2];

  // Degenerate: a repeated corner, or an area below a tiny fraction of the mesh's scale.
  const double diag = a.stats.box.diagonal();
  const double area_floor = 1e-14 * diag * diag;
  a.face_degenerate.assign(m, 0);
  a.face_duplicate.assign(m, 0);
  int degenerate = 0, duplicate = 0;
  std::vector<std::pair<std::array<int, 3>, int>> keys;  // sorted corners -> face
  keys.reserve(m);
  for (int f = 0; f < m; ++f) {
    const auto& t = raw.triangles[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ||
        is_degenerate(raw.points[t[0]], raw.points[t[1]], raw.points[t[2]], area_floor)) {
      a.face_degenerate[f] = 1;
      ++degenerate;
      continue;
    }
    std::array<int, 3> key = t;
    std::sort(key.begin(), key.end());
    keys.emplace_back(key, f);
  }
  std::sort(keys.begin(), keys.end());
  for (size_t i = 1; i < keys.size(); ++i) {
    if (keys[i].first == keys[i - 1].first) {
      a.face_duplicate[keys[i].second] = 1;  // the later copy in sort order is the extra one
      ++duplicate;
    }
  }
  if (degenerate)
    add(a, "degenerate_faces", Severity::Error, degenerate,
        plural(degenerate, "face is", "faces are") + " degenerate (zero area or a repeated corner)");
  if (duplicate)
    add(a, "duplicate_faces", Severity::Error, duplicate,
        plural(duplicate, "face repeats", "faces repeat") + " another face's corners");

  a.stats.area = surface_area(V, F);
  // Topology on the faces that would survive repair, so that one bad face does not hide
  // the state of the rest.
  std::vector<int> keep;
  for (int f = 0; f < m; ++f)
    if (!a.face_degenerate[f] && !a.face_duplicate[f]) keep.push_back(f);
  Faces kept(keep.size(), 3);
  for (size_t i = 0; i < keep.size(); ++i) kept.row(i) = F.row(keep[i]);
  analyse_topology(V, kept, a);
  return a;
}

// Gives every bow-tie vertex one copy per fan of faces (the first fan keeps the vertex, the
// others get copies appended at the same position) over the faces not `skipped`. Returns
// each point's original index; `raw` then holds the copies.
std::vector<int> split_bowtie_vertices(RawMesh& raw, const std::vector<char>& skipped) {
  const int n = static_cast<int>(raw.points.size());
  std::vector<int> faces;
  for (int f = 0; f < static_cast<int>(raw.triangles.size()); ++f)
    if (skipped.empty() || !skipped[f]) faces.push_back(f);
  Faces F(faces.size(), 3);
  for (size_t i = 0; i < faces.size(); ++i)
    for (int k = 0; k < 3; ++k) F(i, k) = raw.triangles[faces[i]][k];
  const std::vector<int> fan = corner_fans(F, edge_uses(F));
  std::vector<int> origin(n);
  std::iota(origin.begin(), origin.end(), 0);
  std::vector<int> first_fan(n, -1);
  std::map<int, int> copy_of_fan;  // fan root -> its vertex copy
  for (size_t i = 0; i < faces.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      int& v = raw.triangles[faces[i]][k];
      const int root = fan[3 * i + k];
      if (first_fan[v] < 0) first_fan[v] = root;
      if (first_fan[v] == root) continue;
      auto [it, added] = copy_of_fan.try_emplace(root, static_cast<int>(raw.points.size()));
      if (added) {
        const Eigen::Vector3d position = raw.points[v];
        raw.points.push_back(position);
        origin.push_back(v);
      }
      v = it->second;
    }
  return origin;
}

}  // namespace

const char* to_string(Severity severity) {
  switch (severity) {
    case Severity::Info: return "info";
    case Severity::Warning: return "warning";
    case Severity::Error: return "error";
  }
  return "?";
}

bool MeshReport::has_errors() const {
  return std::any_of(findings.begin(), findings.end(),
                     [](const Finding& f) { return f.severity == Severity::Error; });
}

std::string MeshReport::first_error() const {
  for (const auto& f : findings)
    if (f.severity == Severity::Error) return file + ": " + f.message;
  return {};
}

MeshReport inspect_mesh(const RawMesh& raw, const std::string& file) {
  Analysis a = analyse(raw);
  return MeshReport{file, a.stats, std::move(a.findings)};
}

LoadedMesh clean_mesh(const RawMesh& file_mesh, const std::string& file,
                      const LoadOptions& options) {
  Analysis a = analyse(file_mesh);
  LoadedMesh out;
  out.file_vertices = static_cast<int>(file_mesh.points.size());
  // Repair splits bow-tie vertices (one vertex per fan of faces) where no edge is
  // non-manifold; the analysis is then that of the split mesh, whose copies map back to
  // their file vertex.
  auto finding = [&](const char* code) {
    return std::find_if(a.findings.begin(), a.findings.end(),
                        [&](const Finding& f) { return f.code == code; });
  };
  RawMesh split;
  std::vector<int> origin;
  const bool split_bowties = options.repair && finding("non_manifold_vertex") != a.findings.end() &&
                             finding("non_manifold_edge") == a.findings.end();
  if (split_bowties) {
    const int bowties = finding("non_manifold_vertex")->count;
    std::vector<char> skipped(file_mesh.triangles.size(), 0);
    for (size_t f = 0; f < skipped.size(); ++f)
      skipped[f] = a.face_degenerate[f] || a.face_duplicate[f];
    split = file_mesh;
    origin = split_bowtie_vertices(split, skipped);
    a = analyse(split);
    a.stats.vertices = out.file_vertices;
    a.findings.push_back({"non_manifold_vertex", Severity::Warning, bowties,
                          plural(bowties, "vertex joined", "vertices joined") +
                              " separate fans of faces (bow-tie): split, one vertex per fan"});
  }
  const RawMesh& raw = split_bowties ? split : file_mesh;
  auto file_vertex = [&](int v) { return split_bowties ? origin[v] : v; };
  const int n = static_cast<int>(raw.points.size());
  const bool point_set = raw.triangles.empty() && n > 0;

  // Decide which errors remain errors under these options.
  for (auto& f : a.findings) {
    if (f.code == "no_faces" && options.allow_point_set) {
      f.severity = Severity::Info;
      f.message = "a point set: " + plural(n, "point", "points") + ", no faces";
    }
    if (options.repair && (f.code == "degenerate_faces" || f.code == "duplicate_faces")) {
      f.severity = Severity::Warning;
      f.message += " (removed)";
    }
  }
  out.report = MeshReport{file, a.stats, a.findings};
  for (const auto& f : out.report.findings)
    if (f.severity == Severity::Error) throw InputError(file, f.message);

  if (point_set) {
    out.mesh.V.resize(n, 3);
    for (int i = 0; i < n; ++i) out.mesh.V.row(i) = raw.points[i].transpose();
    out.file_index.resize(n);
    std::iota(out.file_index.begin(), out.file_index.end(), 0);
    return out;
  }

  std::vector<std::array<int, 3>> faces;
  for (size_t f = 0; f < raw.triangles.size(); ++f)
    if (!a.face_degenerate[f] && !a.face_duplicate[f]) faces.push_back(raw.triangles[f]);
  if (faces.empty()) throw InputError(file, "no usable faces remain after removing degenerate ones");

  // Keep the largest component (by face count), then drop unreferenced vertices.
  Faces F(faces.size(), 3);
  for (size_t f = 0; f < faces.size(); ++f) F.row(f) << faces[f][0], faces[f][1], faces[f][2];
  std::vector<int> label;
  connected_components(n, F, label);
  std::map<int, int> component_faces;
  for (int f = 0; f < F.rows(); ++f) ++component_faces[label[F(f, 0)]];
  int keep_label = -1, best = -1;
  for (const auto& [l, count] : component_faces)
    if (count > best) best = count, keep_label = l;

  std::vector<int> kept_faces;
  std::vector<char> used(n, 0);
  for (int f = 0; f < F.rows(); ++f) {
    if (options.keep_largest_component && label[F(f, 0)] != keep_label) continue;
    kept_faces.push_back(f);
    for (int k = 0; k < 3; ++k) used[F(f, k)] = 1;
  }
  std::vector<int> new_index(n, -1);  // kept vertices stay in file order
  int next = 0;
  for (int v = 0; v < n; ++v) new_index[v] = used[v] ? next++ : -1;

  out.mesh.V.resize(next, 3);
  out.file_index.resize(next);
  for (int v = 0; v < n; ++v) {
    if (new_index[v] < 0) continue;
    out.mesh.V.row(new_index[v]) = raw.points[v].transpose();
    out.file_index[new_index[v]] = file_vertex(v);
  }
  out.mesh.F.resize(kept_faces.size(), 3);
  for (size_t i = 0; i < kept_faces.size(); ++i)
    for (int k = 0; k < 3; ++k) out.mesh.F(i, k) = new_index[F(kept_faces[i], k)];

  // A closed surface whose faces point inward is flipped so normals face outward.
  if (out.report.stats.closed && out.report.stats.components >= 1 &&
      signed_volume(out.mesh.V, out.mesh.F) < 0) {
    out.mesh.F.col(1).swap(out.mesh.F.col(2));
    out.report.findings.push_back({"inward_orientation", Severity::Warning, 0,
                                   "faces were oriented inward and have been flipped"});
  }
  return out;
}

LoadedMesh load_mesh(const std::filesystem::path& path, const LoadOptions& options) {
  return clean_mesh(read_raw_mesh(path, options.max_vertices), path.string(), options);
}

}  // namespace bsc

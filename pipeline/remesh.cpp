#include "remesh.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>
#include <numeric>
#include <stdexcept>
#include <string>

#include "topology.h"

namespace bsc {
namespace {

struct Traits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
};
using OMesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;

OMesh to_openmesh(const Mesh& mesh) {
  OMesh om;
  om.reserve(mesh.V.rows(), mesh.F.rows() * 3 / 2, mesh.F.rows());
  std::vector<OMesh::VertexHandle> handles(mesh.V.rows());
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    handles[v] = om.add_vertex(OMesh::Point(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2)));
  int rejected = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k)
      if (mesh.F(f, k) < 0 || mesh.F(f, k) >= mesh.V.rows())
        throw std::invalid_argument("remesh: face index out of range");
    if (!om.add_face(handles[mesh.F(f, 0)], handles[mesh.F(f, 1)], handles[mesh.F(f, 2)])
             .is_valid())
      ++rejected;
  }
  if (rejected > 0)
    throw std::invalid_argument("remesh: " + std::to_string(rejected) + " faces are non-manifold");
  return om;
}

// Live vertices and faces as flat arrays; `index` maps OpenMesh vertex index -> output row.
Mesh from_openmesh(const OMesh& om, std::vector<int>* index = nullptr) {
  std::vector<int> map(om.n_vertices(), -1);
  int count = 0;
  for (auto vh : om.vertices())
    if (!om.status(vh).deleted()) map[vh.idx()] = count++;
  Mesh out;
  out.V.resize(count, 3);
  for (auto vh : om.vertices()) {
    if (map[vh.idx()] < 0) continue;
    const auto& p = om.point(vh);
    out.V.row(map[vh.idx()]) << p[0], p[1], p[2];
  }
  std::vector<Eigen::Vector3i> faces;
  faces.reserve(om.n_faces());
  for (auto fh : om.faces()) {
    if (om.status(fh).deleted()) continue;
    Eigen::Vector3i f;
    int k = 0;
    for (auto vh : om.fv_range(fh)) f[k++] = map[vh.idx()];
    faces.push_back(f);
  }
  out.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
    out.F.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  if (index) *index = std::move(map);
  return out;
}

// Records every collapse (v0 removed into v1); a binary module that allows all collapses.
template <typename MeshT>
class ModRecordCollapsesT : public OpenMesh::Decimater::ModBaseT<MeshT> {
 public:
  DECIMATING_MODULE(ModRecordCollapsesT, MeshT, RecordCollapses);
  explicit ModRecordCollapsesT(MeshT& mesh)
      : Base(mesh, true), merged_into(mesh.n_vertices(), -1) {}
  void postprocess_collapse(const CollapseInfo& ci) override {
    merged_into[ci.v0.idx()] = ci.v1.idx();
  }
  std::vector<int> merged_into;
};

}  // namespace

Mesh loop_subdivide(const Mesh& mesh, int iterations) {
  if (iterations <= 0) return mesh;
  OMesh om = to_openmesh(mesh);
  OpenMesh::Subdivider::Uniform::LoopT<OMesh, double> loop;
  loop.attach(om);
  loop(static_cast<size_t>(iterations));
  loop.detach();
  return from_openmesh(om);
}

Decimation decimate(const Mesh& mesh, int target_vertices) {
  Decimation out;
  const int n = static_cast<int>(mesh.V.rows());
  if (target_vertices >= n) {
    out.mesh = mesh;
    out.kept.resize(n);
    std::iota(out.kept.begin(), out.kept.end(), 0);
    out.nearest = out.kept;
    return out;
  }
  OMesh om = to_openmesh(mesh);
  om.update_face_normals();
  using Decimater = OpenMesh::Decimater::DecimaterT<OMesh>;
  Decimater decimater(om);
  OpenMesh::Decimater::ModQuadricT<OMesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<OMesh>::Handle no_flips;
  ModRecordCollapsesT<OMesh>::Handle record;
  decimater.add(quadric);
  decimater.add(no_flips);
  decimater.add(record);
  decimater.module(quadric).unset_max_err();
  if (!decimater.initialize())
    throw std::runtime_error("decimate: OpenMesh decimater did not initialise");
  decimater.decimate_to(static_cast<size_t>(std::max(target_vertices, 4)));
  std::vector<int> merged_into = decimater.module(record).merged_into;

  // Vertices were added in order, so OpenMesh index = original index (no garbage collection).
  std::vector<int> row;
  out.mesh = from_openmesh(om, &row);
  out.kept.assign(out.mesh.V.rows(), -1);
  for (int v = 0; v < n; ++v)
    if (row[v] >= 0) out.kept[row[v]] = v;
  // Follow each removed vertex along its collapses to a survivor (with path compression).
  auto survivor = [&](int v) {
    int u = v;
    while (row[u] < 0 && merged_into[u] >= 0) u = merged_into[u];
    for (int w = v; w != u;) {
      const int next = merged_into[w];
      merged_into[w] = u;
      w = next;
    }
    return u;
  };
  const VertexAdjacency adj = vertex_adjacency(static_cast<int>(out.mesh.V.rows()), out.mesh.F);
  out.nearest.assign(n, -1);
  for (int v = 0; v < n; ++v) {
    const int s = survivor(v);
    if (row[s] < 0) continue;  // vertex of a component that vanished (cannot happen for collapses)
    int cur = row[s];
    double best = (out.mesh.V.row(cur) - mesh.V.row(v)).squaredNorm();
    for (bool moved = true; moved;) {
      moved = false;
      for (int i = adj.offsets[cur]; i < adj.offsets[cur + 1]; ++i) {
        const int w = adj.neighbors[i];
        const double d = (out.mesh.V.row(w) - mesh.V.row(v)).squaredNorm();
        if (d < best) {
          best = d;
          cur = w;
          moved = true;
        }
      }
    }
    out.nearest[v] = cur;
  }
  return out;
}

}  // namespace bsc

#include "voxel_shapes.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <map>

namespace bsc::test {

void VoxelGrid::fill(int x0, int y0, int z0, int x1, int y1, int z1) {
  for (int z = z0; z < z1; ++z)
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) filled[x + nx * (y + ny * z)] = 1;
}

bool VoxelGrid::at(int x, int y, int z) const {
  if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) return false;
  return filled[x + nx * (y + ny * z)] != 0;
}

namespace {

void subdivide(std::vector<Eigen::Vector3d>& v, std::vector<std::array<int, 3>>& f) {
  std::map<std::pair<int, int>, int> mid;
  auto middle = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    v.push_back(0.5 * (v[a] + v[b]));
    return mid[key] = static_cast<int>(v.size()) - 1;
  };
  std::vector<std::array<int, 3>> next;
  for (const auto& t : f) {
    const int a = middle(t[0], t[1]), b = middle(t[1], t[2]), c = middle(t[2], t[0]);
    next.push_back({t[0], a, c});
    next.push_back({t[1], b, a});
    next.push_back({t[2], c, b});
    next.push_back({a, b, c});
  }
  f = std::move(next);
}

// Taubin smoothing (lambda | mu): rounds corners without the shrinking of plain averaging.
void smooth(std::vector<Eigen::Vector3d>& v, const std::vector<std::array<int, 3>>& f, int rounds) {
  std::vector<std::vector<int>> nbr(v.size());
  for (const auto& t : f)
    for (int k = 0; k < 3; ++k) {
      nbr[t[k]].push_back(t[(k + 1) % 3]);
      nbr[t[(k + 1) % 3]].push_back(t[k]);
    }
  for (auto& n : nbr) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  for (int r = 0; r < rounds; ++r)
    for (double step : {0.5, -0.53}) {
      std::vector<Eigen::Vector3d> next = v;
      for (size_t i = 0; i < v.size(); ++i) {
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (int j : nbr[i]) mean += v[j];
        mean /= static_cast<double>(nbr[i].size());
        next[i] = v[i] + step * (mean - v[i]);
      }
      v = std::move(next);
    }
}

}  // namespace

Mesh voxel_surface(const VoxelGrid& g, int subdivisions, double voxel_size) {
  std::map<std::array<int, 3>, int> corner;
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> f;
  auto id = [&](int x, int y, int z) {
    const std::array<int, 3> key = {x, y, z};
    const auto it = corner.find(key);
    if (it != corner.end()) return it->second;
    v.push_back(Eigen::Vector3d(x, y, z));
    return corner[key] = static_cast<int>(v.size()) - 1;
  };
  const int dirs[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        if (!g.at(x, y, z)) continue;
        for (const auto& d : dirs) {
          if (g.at(x + d[0], y + d[1], z + d[2])) continue;
          // The face's four corners: fix the normal axis at the outer side, walk the other two.
          const int axis = d[0] != 0 ? 0 : (d[1] != 0 ? 1 : 2);
          const int u = (axis + 1) % 3, w = (axis + 2) % 3;
          std::array<int, 3> base = {x, y, z};
          if (d[axis] > 0) base[axis] += 1;
          std::array<int, 4> q;
          const int du[4] = {0, 1, 1, 0}, dw[4] = {0, 0, 1, 1};
          for (int k = 0; k < 4; ++k) {
            std::array<int, 3> c = base;
            c[u] += du[k];
            c[w] += dw[k];
            q[k] = id(c[0], c[1], c[2]);
          }
          // (u, w, axis) is right-handed, so this winding faces +axis; flip for -axis.
          if (d[axis] < 0) std::swap(q[1], q[3]);
          f.push_back({q[0], q[1], q[2]});
          f.push_back({q[0], q[2], q[3]});
        }
      }
  for (int s = 0; s < subdivisions; ++s) {
    subdivide(v, f);
    smooth(v, f, 4);
  }
  if (subdivisions == 0) smooth(v, f, 4);
  Mesh m;
  m.V.resize(v.size(), 3);
  for (size_t i = 0; i < v.size(); ++i) m.V.row(i) = voxel_size * v[i].transpose();
  m.F.resize(f.size(), 3);
  for (size_t i = 0; i < f.size(); ++i) m.F.row(i) << f[i][0], f[i][1], f[i][2];
  return m;
}

Mesh star(int limbs, int limb_length, int subdivisions, double voxel_size) {
  const int n = 5 + 2 * limb_length;
  VoxelGrid g(n, n, n);
  const int lo = limb_length, hi = limb_length + 5;  // the body
  g.fill(lo, lo, lo, hi, hi, hi);
  const int a = lo + 1, b = lo + 4;  // a limb's 3 x 3 section
  if (limbs > 0) g.fill(hi, a, a, n, b, b);   // +x
  if (limbs > 1) g.fill(0, a, a, lo, b, b);   // -x
  if (limbs > 2) g.fill(a, a, hi, b, b, n);   // +z
  if (limbs > 3) g.fill(a, a, 0, b, b, lo);   // -z
  if (limbs > 4) g.fill(a, hi, a, b, n, b);   // +y
  if (limbs > 5) g.fill(a, 0, a, b, lo, b);   // -y
  return voxel_surface(g, subdivisions, voxel_size);
}

}  // namespace bsc::test

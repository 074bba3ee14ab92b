#include "gltf_import.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>

#include "errors.h"

namespace bsc {
namespace {

using Quat = Eigen::Quaterniond;

class Reader {
 public:
  Reader(const tinygltf::Model& model, std::string file) : model_(model), file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& problem) const { throw InputError(file_, problem); }

  // Accessor elements as doubles, `components` per element (normalised integers scaled to
  // [0, 1] as the specification says).
  std::vector<double> read(int index, int components) const {
    if (index < 0 || index >= static_cast<int>(model_.accessors.size()))
      fail("accessor " + std::to_string(index) + " is missing");
    const tinygltf::Accessor& a = model_.accessors[index];
    if (tinygltf::GetNumComponentsInType(a.type) != components)
      fail("accessor " + std::to_string(index) + " has " +
           std::to_string(tinygltf::GetNumComponentsInType(a.type)) + " components, expected " +
           std::to_string(components));
    if (a.sparse.isSparse)
      fail("sparse accessors are not supported (accessor " + std::to_string(index) + ")");
    // Counts come from the file: bound them before allocating or multiplying (a view's bytes
    // bound its elements; a view-less accessor is all zeros and may not be absurdly long).
    constexpr size_t kMaxElements = size_t{1} << 26;
    if (a.count > kMaxElements)
      fail("accessor " + std::to_string(index) + " declares " + std::to_string(a.count) +
           " elements");
    std::vector<double> out(a.count * components, 0.0);
    if (a.bufferView < 0) return out;  // all zeros, as the specification says
    if (a.bufferView >= static_cast<int>(model_.bufferViews.size()))
      fail("accessor " + std::to_string(index) + " has no buffer view");
    const tinygltf::BufferView& view = model_.bufferViews[a.bufferView];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model_.buffers.size()))
      fail("buffer view without a buffer");
    const auto& data = model_.buffers[view.buffer].data;
    const int size = tinygltf::GetComponentSizeInBytes(a.componentType);
    if (size <= 0) fail("accessor " + std::to_string(index) + " has an unknown component type");
    const size_t element = static_cast<size_t>(size) * components;
    const size_t stride = view.byteStride ? view.byteStride : element;
    const size_t begin = view.byteOffset + a.byteOffset;
    if (a.count > 0 && (a.byteOffset + (a.count - 1) * stride + element > view.byteLength ||
                        view.byteOffset + view.byteLength > data.size()))
      fail("accessor " + std::to_string(index) + " reaches past the end of its buffer");
    for (size_t i = 0; i < a.count; ++i) {
      const unsigned char* p = data.data() + begin + i * stride;
      for (int c = 0; c < components; ++c)
        out[i * components + c] = component(p + c * size, a.componentType, a.normalized);
    }
    return out;
  }

  const tinygltf::Model& model() const { return model_; }

 private:
  static double component(const unsigned char* p, int type, bool normalized) {
    auto load = [p](auto v) {
      std::memcpy(&v, p, sizeof(v));
      return v;
    };
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT:
        return load(float{});
      case TINYGLTF_COMPONENT_TYPE_DOUBLE:
        return load(double{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return load(std::uint8_t{}) / (normalized ? 255.0 : 1.0);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return load(std::uint16_t{}) / (normalized ? 65535.0 : 1.0);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        return load(std::uint32_t{});
      case TINYGLTF_COMPONENT_TYPE_BYTE:
        return normalized ? std::max(load(std::int8_t{}) / 127.0, -1.0) : load(std::int8_t{});
      case TINYGLTF_COMPONENT_TYPE_SHORT:
        return normalized ? std::max(load(std::int16_t{}) / 32767.0, -1.0) : load(std::int16_t{});
      case TINYGLTF_COMPONENT_TYPE_INT:
        return load(std::int32_t{});
      default:
        return 0;
    }
  }

  const tinygltf::Model& model_;
  std::string file_;
};

// A node's local translation and rotation (scale ignored: rig transforms are rigid).
struct Pose {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Quat rotation = Quat::Identity();
};

Pose rest_pose(const tinygltf::Node& node) {
  Pose pose;
  if (node.matrix.size() == 16) {
    Eigen::Matrix4d m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = node.matrix[4 * c + r];
    Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
    for (int c = 0; c < 3; ++c)
      if (R.col(c).norm() > 0) R.col(c).normalize();
    pose.rotation = Quat(R).normalized();
    pose.translation = m.topRightCorner<3, 1>();
    return pose;
  }
  if (node.translation.size() == 3)
    pose.translation = {node.translation[0], node.translation[1], node.translation[2]};
  if (node.rotation.size() == 4)
    pose.rotation =
        Quat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]).normalized();
  return pose;
}

// One animation channel's keys, sampled at a time.
struct Track {
  int node = -1;
  bool rotation = false;
  std::string interpolation;
  std::vector<double> times, values;  // values: 3 or 4 per key (x 3 for CUBICSPLINE)

  Eigen::Vector4d value(size_t key) const {
    const int n = rotation ? 4 : 3;
    const size_t stride = interpolation == "CUBICSPLINE" ? 3 : 1;
    const size_t at = (key * stride + (stride == 3 ? 1 : 0)) * n;  // spline: the middle value
    Eigen::Vector4d v = Eigen::Vector4d::Zero();
    for (int c = 0; c < n; ++c) v[c] = values[at + c];
    return v;
  }

  void apply(double t, Pose& pose) const {
    if (times.empty()) return;
    const size_t hi = std::upper_bound(times.begin(), times.end(), t) - times.begin();
    size_t a = hi == 0 ? 0 : hi - 1, b = std::min(hi, times.size() - 1);
    double s = 0;
    if (b != a && interpolation != "STEP" && times[b] > times[a])
      s = (t - times[a]) / (times[b] - times[a]);
    if (interpolation == "STEP") b = a;
    const Eigen::Vector4d va = value(a), vb = value(b);
    if (rotation) {
      const Quat qa(va[3], va[0], va[1], va[2]), qb(vb[3], vb[0], vb[1], vb[2]);
      pose.rotation = qa.normalized().slerp(s, qb.normalized()).normalized();
    } else {
      pose.translation = ((1 - s) * va + s * vb).head<3>();
    }
  }
};

std::string extras_string(const tinygltf::Value& extras, const std::string& key) {
  if (!extras.IsObject() || !extras.Has(key) || !extras.Get(key).IsString()) return {};
  return extras.Get(key).Get<std::string>();
}

// The GLB container's chunk layout (glTF 2.0, section 4.4): a 12-byte header, a JSON chunk
// and an optional BIN chunk, each an 8-byte chunk header and its length in bytes. tinygltf 2.7
// checks the BIN chunk's length without its 8-byte header and then reads up to 8 bytes past
// the end of the file, so the layout is checked here first. Empty when it holds.
std::string glb_layout_problem(const std::vector<unsigned char>& bytes) {
  auto word = [&](size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, bytes.data() + at, 4);  // GLB is little-endian, as every target here
    return std::uint64_t{v};
  };
  const std::uint64_t size = bytes.size();
  if (size < 20) return "the GLB header is cut short";
  const std::uint64_t length = word(8);
  if (length > size)
    return "the GLB header declares " + std::to_string(length) + " bytes, the file has " +
           std::to_string(size);
  const std::uint64_t json_end = 20 + word(12);
  if (json_end > length) return "the GLB's JSON chunk reaches past the end of the file";
  if (json_end == length) return {};  // no BIN chunk
  if (json_end + 8 > length) return "the GLB's BIN chunk header is cut short";
  if (json_end + 8 + word(json_end) > length)
    return "the GLB's BIN chunk reaches past the end of the file";
  return {};
}

tinygltf::Model load_model(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw InputError(file.string(), "no such file");
  if (std::filesystem::is_directory(file, ec))
    throw InputError(file.string(), "is a directory, not a glTF file");
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(file.string(), "cannot open the file for reading");
  const std::streamoff file_size = in.tellg();
  if (file_size < 0) throw InputError(file.string(), "cannot read the file");
  if (file_size > 0xffffffffLL) throw InputError(file.string(), "too large for glTF");
  // Exactly the file's bytes (no spare capacity), so that a read past the end is the
  // sanitizers' to see.
  std::vector<unsigned char> bytes(static_cast<size_t>(file_size));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), file_size))
    throw InputError(file.string(), "cannot read the file");
  const std::string base_dir = std::filesystem::absolute(file, ec).parent_path().string();

  tinygltf::TinyGLTF loader;
  // A rig needs no images, and tinygltf 2.7 hands the decoder an image's buffer view without
  // checking it against its buffer (a read past the buffer's end): images are not decoded.
  loader.SetImageLoader([](tinygltf::Image*, int, std::string*, std::string*, int, int,
                           const unsigned char*, int, void*) { return true; },
                        nullptr);
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
    if (auto problem = glb_layout_problem(bytes); !problem.empty())
      throw InputError(file.string(), "not a readable glTF file: " + problem);
    ok = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                     static_cast<unsigned>(bytes.size()), base_dir);
  } else {
    ok =
        loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                   static_cast<unsigned>(bytes.size()), base_dir);
  }
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw InputError(file.string(), "not a readable glTF file: " +
                                        (err.empty() ? std::string("unknown error") : err));
  }
  return model;
}

}  // namespace

Rig import_rig_gltf(const std::filesystem::path& path) {
  const std::string file = path.string();
  const tinygltf::Model model = load_model(path);
  const Reader reader(model, file);
  const int num_nodes = static_cast<int>(model.nodes.size());

  // The node forest: one parent at most, no cycle (walks up the tree must end).
  std::vector<int> parent_node(num_nodes, -1);
  for (int i = 0; i < num_nodes; ++i)
    for (int c : model.nodes[i].children) {
      if (c < 0 || c >= num_nodes || parent_node[c] != -1)
        reader.fail("the node hierarchy is not a forest (node " + std::to_string(c) + ")");
      parent_node[c] = i;
    }
  std::vector<char> reaches_root(num_nodes, 0);
  for (int i = 0; i < num_nodes; ++i) {
    std::vector<int> path;
    int n = i;
    while (n >= 0 && !reaches_root[n] && static_cast<int>(path.size()) <= num_nodes) {
      path.push_back(n);
      n = parent_node[n];
    }
    if (static_cast<int>(path.size()) > num_nodes)
      reader.fail("the node hierarchy has a cycle through node " + std::to_string(i));
    for (int p : path) reaches_root[p] = 1;
  }

  // The skinned mesh and its skin.
  int mesh_node = -1;
  for (int i = 0; i < num_nodes && mesh_node < 0; ++i)
    if (model.nodes[i].mesh >= 0 && model.nodes[i].skin >= 0) mesh_node = i;
  if (mesh_node < 0) reader.fail("no skinned mesh (a node with a mesh and a skin)");
  const tinygltf::Node& skinned = model.nodes[mesh_node];
  if (skinned.mesh >= static_cast<int>(model.meshes.size()) ||
      skinned.skin >= static_cast<int>(model.skins.size()))
    reader.fail("the skinned node refers to a missing mesh or skin");
  const tinygltf::Skin& skin = model.skins[skinned.skin];
  const int skin_size = static_cast<int>(skin.joints.size());

  // Skeleton joints: skin joints that are not bone-end markers.
  std::vector<int> joint_of_node(num_nodes, -1);  // node -> skeleton joint
  std::vector<int> joint_of_skin(skin_size, -1);  // skin joint -> skeleton joint (end -> its leaf)
  std::vector<int> skeleton_nodes, skeleton_skin_index;
  for (int s = 0; s < skin_size; ++s) {
    const int node = skin.joints[s];
    if (node < 0 || node >= num_nodes) reader.fail("the skin refers to a missing node");
    if (std::count(skin.joints.begin(), skin.joints.end(), node) > 1)
      reader.fail("the skin lists node " + std::to_string(node) + " more than once");
    if (model.nodes[node].extras.IsObject() && model.nodes[node].extras.Has("bsc_end_of")) continue;
    joint_of_node[node] = static_cast<int>(skeleton_nodes.size());
    joint_of_skin[s] = joint_of_node[node];
    skeleton_nodes.push_back(node);
    skeleton_skin_index.push_back(s);
  }
  const int J = static_cast<int>(skeleton_nodes.size());
  if (J == 0) reader.fail("the skin has no joints");
  auto joint_ancestor = [&](int node) {
    for (int p = parent_node[node]; p >= 0; p = parent_node[p])
      if (joint_of_node[p] >= 0) return joint_of_node[p];
    return -1;
  };
  for (int s = 0; s < skin_size; ++s)
    if (joint_of_skin[s] < 0) joint_of_skin[s] = joint_ancestor(skin.joints[s]);

  // Bind globals from the inverse bind matrices: [B_j | p_j].
  std::vector<double> ibm;
  if (skin.inverseBindMatrices >= 0) {
    ibm = reader.read(skin.inverseBindMatrices, 16);
    if (static_cast<int>(ibm.size()) != 16 * skin_size)
      reader.fail("the inverse bind matrices do not match the skin's joints");
  }
  Rig rig;
  std::vector<Quat> bind_rotation(J, Quat::Identity());
  for (int j = 0; j < J; ++j) {
    Joint joint;
    joint.name = model.nodes[skeleton_nodes[j]].name;
    joint.parent = joint_ancestor(skeleton_nodes[j]);
    const auto& extras = model.nodes[skeleton_nodes[j]].extras;
    joint.helper = extras.IsObject() && extras.Has("bsc_helper") &&
                   extras.Get("bsc_helper").IsBool() && extras.Get("bsc_helper").Get<bool>();
    if (!ibm.empty()) {
      Eigen::Matrix4d m;
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) m(r, c) = ibm[16 * skeleton_skin_index[j] + 4 * c + r];
      const Eigen::Matrix4d bind = m.inverse();
      if (!bind.allFinite())
        reader.fail("the inverse bind matrix of joint '" + joint.name + "' is singular");
      Eigen::Matrix3d R = bind.topLeftCorner<3, 3>();
      for (int c = 0; c < 3; ++c) R.col(c).normalize();
      bind_rotation[j] = Quat(R).normalized();
      joint.position = bind.topRightCorner<3, 1>();
    }
    rig.skeleton.joints.push_back(joint);
  }

  // The bind mesh.
  const tinygltf::Mesh& mesh = model.meshes[skinned.mesh];
  if (mesh.primitives.size() != 1)
    reader.fail("the skinned mesh has " + std::to_string(mesh.primitives.size()) +
                " primitives, expected one");
  const tinygltf::Primitive& prim = mesh.primitives[0];
  auto attribute = [&](const std::string& name) {
    const auto it = prim.attributes.find(name);
    if (it == prim.attributes.end()) reader.fail("the skinned mesh has no " + name);
    return it->second;
  };
  const auto positions = reader.read(attribute("POSITION"), 3);
  const int n = static_cast<int>(positions.size() / 3);
  rig.bind_mesh.V = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
      positions.data(), n, 3);
  if (prim.mode == TINYGLTF_MODE_TRIANGLES || prim.mode == -1) {
    std::vector<double> indices;
    if (prim.indices >= 0) {
      indices = reader.read(prim.indices, 1);
    } else {
      indices.resize(n);
      for (int i = 0; i < n; ++i) indices[i] = i;
    }
    if (indices.size() % 3) reader.fail("the triangle index count is not a multiple of 3");
    rig.bind_mesh.F.resize(static_cast<Eigen::Index>(indices.size() / 3), 3);
    for (size_t k = 0; k < indices.size(); ++k) {
      if (indices[k] < 0 || indices[k] >= n) reader.fail("a triangle index is out of range");
      rig.bind_mesh.F(k / 3, k % 3) = static_cast<int>(indices[k]);
    }
  } else if (prim.mode != TINYGLTF_MODE_POINTS) {
    reader.fail("the skinned mesh is neither triangles nor points");
  }

  const auto joints = reader.read(attribute("JOINTS_0"), 4);
  const auto weights = reader.read(attribute("WEIGHTS_0"), 4);
  if (joints.size() != positions.size() / 3 * 4 || weights.size() != joints.size())
    reader.fail("JOINTS_0 / WEIGHTS_0 do not have one element per vertex");
  rig.weights.joints.setZero(n, kMaxInfluences);
  rig.weights.weights.setZero(n, kMaxInfluences);
  for (int i = 0; i < n; ++i) {
    double sum = 0;
    for (int k = 0; k < 4; ++k) {
      const double w = weights[4 * i + k];
      if (!(w >= 0)) reader.fail("vertex " + std::to_string(i) + " has a negative weight");
      if (w == 0) continue;
      const int s = static_cast<int>(joints[4 * i + k]);
      if (s < 0 || s >= skin_size || joint_of_skin[s] < 0)
        reader.fail("vertex " + std::to_string(i) + " refers to a joint out of range");
      rig.weights.joints(i, k) = joint_of_skin[s];
      rig.weights.weights(i, k) = w;
      sum += w;
    }
    if (!(sum > 0)) reader.fail("vertex " + std::to_string(i) + " has no weight");
    rig.weights.weights.row(i) /= sum;
  }

  // Frames: the keys of the first animation (the longest time track when they differ).
  std::vector<Track> tracks;
  std::vector<double> times;
  if (!model.animations.empty()) {
    const tinygltf::Animation& animation = model.animations[0];
    for (const auto& channel : animation.channels) {
      if (channel.target_path != "translation" && channel.target_path != "rotation") continue;
      if (channel.sampler < 0 || channel.sampler >= static_cast<int>(animation.samplers.size()))
        reader.fail("an animation channel has no sampler");
      if (channel.target_node < 0 || channel.target_node >= num_nodes)
        reader.fail("an animation channel targets a missing node");
      const auto& sampler = animation.samplers[channel.sampler];
      Track track;
      track.node = channel.target_node;
      track.rotation = channel.target_path == "rotation";
      track.interpolation = sampler.interpolation.empty() ? "LINEAR" : sampler.interpolation;
      track.times = reader.read(sampler.input, 1);
      track.values = reader.read(sampler.output, track.rotation ? 4 : 3);
      const size_t per_key = track.interpolation == "CUBICSPLINE" ? 3 : 1;
      if (track.values.size() != track.times.size() * per_key * (track.rotation ? 4 : 3))
        reader.fail("an animation sampler's output does not match its input");
      if (!std::is_sorted(track.times.begin(), track.times.end()))
        reader.fail("animation key times are not increasing");
      if (track.times.size() > times.size()) times = track.times;
      tracks.push_back(std::move(track));
    }
  }

  std::vector<Pose> rest(num_nodes);
  for (int i = 0; i < num_nodes; ++i) rest[i] = rest_pose(model.nodes[i]);
  const auto& extras = model.asset.extras;
  std::vector<std::string> frame_files;
  if (extras.IsObject() && extras.Has("frames") && extras.Get("frames").IsArray())
    for (size_t k = 0; k < extras.Get("frames").ArrayLen(); ++k)
      frame_files.push_back(extras.Get("frames").Get(static_cast<int>(k)).IsString()
                                ? extras.Get("frames").Get(static_cast<int>(k)).Get<std::string>()
                                : std::string());
  if (frame_files.size() != times.size()) frame_files.assign(times.size(), std::string());

  for (size_t k = 0; k < times.size(); ++k) {
    std::vector<Pose> local = rest;
    for (const auto& track : tracks) track.apply(times[k], local[track.node]);
    std::vector<RigidTransform> global(num_nodes);
    std::vector<char> done(num_nodes, 0);
    auto global_of = [&](auto&& self, int node) -> const RigidTransform& {
      if (!done[node]) {
        const RigidTransform mine{local[node].rotation, local[node].translation};
        global[node] = parent_node[node] >= 0 ? self(self, parent_node[node]) * mine : mine;
        done[node] = 1;
      }
      return global[node];
    };
    RigFrame frame;
    frame.file = frame_files[k];
    for (int j = 0; j < J; ++j)  // G_j = N_j B_j^-1 (rig.h: the bind global is a translation)
      frame.global.push_back(global_of(global_of, skeleton_nodes[j]) *
                             RigidTransform{bind_rotation[j].conjugate(), Eigen::Vector3d::Zero()});
    rig.frames.push_back(std::move(frame));
  }

  rig.source_file = extras_string(extras, "source");
  rig.fps = 30;
  if (extras.IsObject() && extras.Has("fps") && extras.Get("fps").IsNumber() &&
      extras.Get("fps").GetNumberAsDouble() > 0)
    rig.fps = extras.Get("fps").GetNumberAsDouble();
  else if (times.size() >= 2 && times[1] > times[0])
    rig.fps = 1.0 / (times[1] - times[0]);

  if (auto problem = validate_rig(rig); !problem.empty())
    reader.fail("not a usable rig: " + problem);
  return rig;
}

}  // namespace bsc

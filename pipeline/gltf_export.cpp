#include "gltf_export.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "atomic_file.h"
#include "errors.h"
#include "gltf_bones.h"

namespace bsc {
namespace {

using Quat = Eigen::Quaterniond;

// Appends typed arrays to the model's single buffer, one 4-byte aligned buffer view each.
struct BufferBuilder {
  tinygltf::Model& model;

  int add_view(const void* data, size_t bytes, int target) {
    auto& buffer = model.buffers[0].data;
    buffer.resize((buffer.size() + 3) / 4 * 4, 0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buffer.size();
    view.byteLength = bytes;
    view.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    buffer.insert(buffer.end(), p, p + bytes);
    model.bufferViews.push_back(view);
    return static_cast<int>(model.bufferViews.size()) - 1;
  }

  int add_accessor(int view, size_t byte_offset, int component_type, int type, size_t count) {
    tinygltf::Accessor a;
    a.bufferView = view;
    a.byteOffset = byte_offset;
    a.componentType = component_type;
    a.type = type;
    a.count = count;
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size()) - 1;
  }

  // Float data with `components` values per element; min/max from the stored floats.
  int add_floats(const std::vector<float>& values, int type, int components, int target,
                 bool bounds) {
    const int view = add_view(values.data(), values.size() * sizeof(float), target);
    const int a =
        add_accessor(view, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, type, values.size() / components);
    if (bounds) set_bounds(a, values, components);
    return a;
  }

  void set_bounds(int accessor, const std::vector<float>& values, int components) {
    auto& a = model.accessors[accessor];
    a.minValues.assign(components, std::numeric_limits<double>::infinity());
    a.maxValues.assign(components, -std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < values.size(); ++i) {
      const size_t c = i % components;
      a.minValues[c] = std::min<double>(a.minValues[c], values[i]);
      a.maxValues[c] = std::max<double>(a.maxValues[c], values[i]);
    }
  }
};

std::vector<double> vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
std::vector<double> vec(const Quat& q) { return {q.x(), q.y(), q.z(), q.w()}; }
RigidTransform rotation_only(const Quat& q) { return {q, Eigen::Vector3d::Zero()}; }

void append_matrix(std::vector<float>& out, const RigidTransform& t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = t.rotation.toRotationMatrix();
  m.topRightCorner<3, 1>() = t.translation;
  for (int c = 0; c < 4; ++c)  // glTF matrices are column-major
    for (int r = 0; r < 4; ++r) out.push_back(static_cast<float>(m(r, c)));
}

std::string display_name(const std::string& name, int j) {
  return name.empty() ? "joint_" + std::to_string(j) : name;
}

// A file name as a relative URI reference (RFC 3986: unreserved characters stay).
std::string uri_for_file_name(const std::string& name) {
  static const char* hex = "0123456789ABCDEF";
  std::string uri;
  for (unsigned char c : name) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~') {
      uri += static_cast<char>(c);
    } else {
      uri += '%';
      uri += hex[c >> 4];
      uri += hex[c & 15];
    }
  }
  return uri;
}

void add_mesh(const Rig& rig, const BoneLayout& layout, BufferBuilder& b) {
  tinygltf::Model& model = b.model;
  const Mesh& mesh = rig.bind_mesh;
  const int n = mesh.num_vertices();
  tinygltf::Primitive prim;

  std::vector<float> positions(3 * static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) positions[3 * i + c] = static_cast<float>(mesh.V(i, c));
  prim.attributes["POSITION"] =
      b.add_floats(positions, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true);

  if (!mesh.is_point_set()) {
    const auto N = vertex_normals(mesh.V, mesh.F);
    std::vector<float> normals(3 * static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d v = N.row(i).transpose();
      // The validator requires unit normals; a vertex without area around it gets any.
      v = v.norm() > 0.5 ? v.normalized() : Eigen::Vector3d::UnitY();
      for (int c = 0; c < 3; ++c) normals[3 * i + c] = static_cast<float>(v[c]);
    }
    prim.attributes["NORMAL"] =
        b.add_floats(normals, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  }

  const auto skin = gltf_skin_attributes(rig.weights);
  const size_t skin_joints = rig.skeleton.joints.size() + layout.ends.size();
  if (skin_joints <= 256) {
    std::vector<std::uint8_t> joints(4 * static_cast<size_t>(n));
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 4; ++k) joints[4 * i + k] = static_cast<std::uint8_t>(skin.joints(i, k));
    const int view = b.add_view(joints.data(), joints.size(), TINYGLTF_TARGET_ARRAY_BUFFER);
    prim.attributes["JOINTS_0"] =
        b.add_accessor(view, 0, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, n);
  } else {
    const int view = b.add_view(skin.joints.data(), skin.joints.size() * sizeof(std::uint16_t),
                                TINYGLTF_TARGET_ARRAY_BUFFER);
    prim.attributes["JOINTS_0"] =
        b.add_accessor(view, 0, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, n);
  }
  const int weights_view = b.add_view(skin.weights.data(), skin.weights.size() * sizeof(float),
                                      TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.attributes["WEIGHTS_0"] =
      b.add_accessor(weights_view, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, n);

  if (mesh.is_point_set()) {
    prim.mode = TINYGLTF_MODE_POINTS;
  } else {
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    const size_t count = 3 * static_cast<size_t>(mesh.num_faces());
    // 65535 is the primitive-restart value of 16-bit indices: not usable as an index.
    if (n <= 65535) {
      std::vector<std::uint16_t> indices(count);
      for (size_t f = 0; f < count; ++f)
        indices[f] = static_cast<std::uint16_t>(mesh.F(f / 3, f % 3));
      const int view = b.add_view(indices.data(), count * 2, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      prim.indices = b.add_accessor(view, 0, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                    TINYGLTF_TYPE_SCALAR, count);
    } else {
      std::vector<std::uint32_t> indices(count);
      for (size_t f = 0; f < count; ++f)
        indices[f] = static_cast<std::uint32_t>(mesh.F(f / 3, f % 3));
      const int view = b.add_view(indices.data(), count * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      prim.indices = b.add_accessor(view, 0, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                    TINYGLTF_TYPE_SCALAR, count);
    }
  }

  tinygltf::Mesh m;
  m.primitives.push_back(prim);
  model.meshes.push_back(m);
}

// Joint nodes (skeleton joints, then ends), the skin and its inverse bind matrices.
void add_skeleton(const Rig& rig, const BoneLayout& layout, BufferBuilder& b) {
  tinygltf::Model& model = b.model;
  const Skeleton& skeleton = rig.skeleton;
  const int J = skeleton.size();
  tinygltf::Skin skin;
  skin.name = "armature";
  std::vector<float> inverse_bind;
  for (int j = 0; j < J; ++j) {
    const Joint& joint = skeleton.joints[j];
    const RigidTransform bind{layout.bind_rotation[j], joint.position};
    const RigidTransform parent_bind = joint.parent >= 0
                                           ? RigidTransform{layout.bind_rotation[joint.parent],
                                                            skeleton.joints[joint.parent].position}
                                           : RigidTransform{};
    const RigidTransform local = parent_bind.inverse() * bind;
    tinygltf::Node node;
    node.name = display_name(joint.name, j);
    node.translation = vec(local.translation);
    node.rotation = vec(local.rotation);
    if (joint.helper) {
      // Read back by gltf_import: a helper bone is no joint of the skeleton.
      tinygltf::Value::Object extras;
      extras["bsc_helper"] = tinygltf::Value(true);
      node.extras = tinygltf::Value(extras);
    }
    model.nodes.push_back(node);
    skin.joints.push_back(j);
    append_matrix(inverse_bind, bind.inverse());
  }
  for (size_t e = 0; e < layout.ends.size(); ++e) {
    const BoneEnd& end = layout.ends[e];
    const RigidTransform leaf_bind{layout.bind_rotation[end.joint],
                                   skeleton.joints[end.joint].position};
    const RigidTransform bind{layout.bind_rotation[end.joint], end.position};
    tinygltf::Node node;
    node.name = end.name;
    node.translation = vec((leaf_bind.inverse() * bind).translation);
    tinygltf::Value::Object extras;
    extras["bsc_end_of"] =
        tinygltf::Value(display_name(skeleton.joints[end.joint].name, end.joint));
    node.extras = tinygltf::Value(extras);
    const int index = J + static_cast<int>(e);
    model.nodes.push_back(node);
    model.nodes[end.joint].children.push_back(index);
    skin.joints.push_back(index);
    append_matrix(inverse_bind, bind.inverse());
  }
  for (int j = 0; j < J; ++j)
    if (skeleton.joints[j].parent >= 0)
      model.nodes[skeleton.joints[j].parent].children.push_back(j);
  for (int j = 0; j < J; ++j)  // children in index order, ends last
    std::sort(model.nodes[j].children.begin(), model.nodes[j].children.end());
  skin.inverseBindMatrices = b.add_floats(inverse_bind, TINYGLTF_TYPE_MAT4, 16, 0, false);
  for (int j = 0; j < J; ++j)
    if (skeleton.joints[j].parent < 0) skin.skeleton = j;
  model.skins.push_back(skin);
}

// One LINEAR translation and rotation channel per skeleton joint, all sharing one time
// accessor: node local = (G_parent B_parent)^-1 (G_j B_j).
void add_animation(const Rig& rig, const BoneLayout& layout, BufferBuilder& b) {
  const int K = static_cast<int>(rig.frames.size());
  if (K == 0) return;
  const int J = rig.skeleton.size();
  std::vector<float> times(K);
  for (int k = 0; k < K; ++k) {
    times[k] = static_cast<float>(k / rig.fps);
    if (k > 0 && !(times[k] > times[k - 1]))
      throw InputError(
          "", "fps " + std::to_string(rig.fps) + " is too high: key times coincide in float");
  }
  const int input = b.add_floats(times, TINYGLTF_TYPE_SCALAR, 1, 0, true);

  std::vector<float> translations(3 * static_cast<size_t>(J) * K),
      rotations(4 * static_cast<size_t>(J) * K);
  std::vector<Quat> previous(J, Quat(0, 0, 0, 0));
  for (int k = 0; k < K; ++k) {
    const auto local = local_transforms(rig.skeleton, rig.frames[k].global);
    for (int j = 0; j < J; ++j) {
      const int p = rig.skeleton.joints[j].parent;
      const RigidTransform node =
          rotation_only(p >= 0 ? layout.bind_rotation[p] : Quat::Identity()).inverse() * local[j] *
          rotation_only(layout.bind_rotation[j]);
      Quat q = node.rotation.normalized();
      if (k > 0 && q.coeffs().dot(previous[j].coeffs()) < 0) q.coeffs() = -q.coeffs();  // no flips
      previous[j] = q;
      const size_t t = (static_cast<size_t>(j) * K + k);
      for (int c = 0; c < 3; ++c) translations[3 * t + c] = static_cast<float>(node.translation[c]);
      Eigen::Vector4f qf = q.coeffs().cast<float>();  // x y z w, as glTF
      qf /= qf.norm();
      for (int c = 0; c < 4; ++c) rotations[4 * t + c] = qf[c];
    }
  }

  tinygltf::Model& model = b.model;
  const int translation_view =
      b.add_view(translations.data(), translations.size() * sizeof(float), 0);
  const int rotation_view = b.add_view(rotations.data(), rotations.size() * sizeof(float), 0);
  tinygltf::Animation animation;
  animation.name = "sequence";
  for (int j = 0; j < J; ++j) {
    const size_t offset = static_cast<size_t>(j) * K;
    const int t = b.add_accessor(translation_view, offset * 12, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                 TINYGLTF_TYPE_VEC3, K);
    const int r = b.add_accessor(rotation_view, offset * 16, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                 TINYGLTF_TYPE_VEC4, K);
    for (const auto& [accessor, path] : {std::pair{t, "translation"}, std::pair{r, "rotation"}}) {
      tinygltf::AnimationSampler sampler;
      sampler.input = input;
      sampler.output = accessor;
      sampler.interpolation = "LINEAR";
      animation.samplers.push_back(sampler);
      tinygltf::AnimationChannel channel;
      channel.sampler = static_cast<int>(animation.samplers.size()) - 1;
      channel.target_node = j;
      channel.target_path = path;
      animation.channels.push_back(channel);
    }
  }
  model.animations.push_back(animation);
}

tinygltf::Model build_model(const Rig& rig) {
  const BoneLayout layout = bone_layout(rig);
  const size_t skin_joints = rig.skeleton.joints.size() + layout.ends.size();
  if (skin_joints > 65536) throw InputError("", "more than 65536 joints cannot be stored in glTF");

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = std::string("BSC Rig ") + BSC_VERSION;
  tinygltf::Value::Array frame_files;
  for (const auto& f : rig.frames) frame_files.emplace_back(f.file);
  tinygltf::Value::Object extras;
  extras["source"] = tinygltf::Value(rig.source_file);
  extras["frames"] = tinygltf::Value(frame_files);
  extras["fps"] = tinygltf::Value(rig.fps);
  model.asset.extras = tinygltf::Value(extras);
  model.buffers.emplace_back();

  BufferBuilder b{model};
  add_skeleton(rig, layout, b);
  add_mesh(rig, layout, b);
  add_animation(rig, layout, b);

  // The skinned mesh node is a scene root without a transform (joint transforms alone place
  // a skinned mesh; the validator warns otherwise).
  tinygltf::Node mesh_node;
  const std::string stem = std::filesystem::path(rig.source_file).stem().string();
  mesh_node.name = stem.empty() ? "mesh" : stem;
  model.meshes[0].name = mesh_node.name;
  mesh_node.mesh = 0;
  mesh_node.skin = 0;
  model.nodes.push_back(mesh_node);

  tinygltf::Scene scene;
  scene.nodes = {static_cast<int>(model.nodes.size()) - 1, model.skins[0].skeleton};
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  return model;
}

void write_glb(const tinygltf::Model& model, const std::filesystem::path& out) {
  write_file_atomically(
      out,
      [&](std::ostream& stream) {
        tinygltf::TinyGLTF writer;
        if (!writer.WriteGltfSceneToStream(&model, stream, false, true))
          throw InputError(out.string(), "the glTF serialiser failed");
      },
      true);
}

// The .bin first, then the .gltf that refers to it: a reader never sees a .gltf whose
// buffer is missing.
void write_gltf_and_bin(tinygltf::Model model, const std::filesystem::path& out) {
  const std::filesystem::path bin = std::filesystem::path(out).replace_extension(".bin");
  std::vector<unsigned char> data;
  data.swap(model.buffers[0].data);
  write_file_atomically(
      bin,
      [&](std::ostream& s) { s.write(reinterpret_cast<const char*>(data.data()), data.size()); },
      true);

  // tinygltf's stream writer embeds buffers as data URIs; it serialises the (now empty)
  // buffer and the reference to the .bin is filled in afterwards.
  std::ostringstream text;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, text, true, false))
    throw InputError(out.string(), "the glTF serialiser failed");
  nlohmann::json json = nlohmann::json::parse(text.str());
  json["buffers"][0]["byteLength"] = data.size();
  json["buffers"][0]["uri"] = uri_for_file_name(bin.filename().string());
  write_text_file_atomically(out, json.dump(2) + "\n");
}

}  // namespace

GltfFormat resolve_gltf_format(const std::filesystem::path& out, GltfFormat requested) {
  std::string ext = out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (requested == GltfFormat::kAuto) return ext == ".gltf" ? GltfFormat::kGltf : GltfFormat::kGlb;
  if (requested == GltfFormat::kGlb && ext == ".gltf")
    throw InputError(out.string(),
                     "a .gltf name for binary glTF output: use a .glb name or the gltf format");
  if (requested == GltfFormat::kGltf && ext != ".gltf")
    throw InputError(out.string(), "glTF JSON output needs a .gltf file name");
  return requested;
}

GltfSkinAttributes gltf_skin_attributes(const SkinWeights& weights) {
  const int n = weights.num_vertices();
  GltfSkinAttributes out;
  out.joints.setZero(n, 4);
  out.weights.setZero(n, 4);
  for (int i = 0; i < n; ++i) {
    // Merge repeated joints, drop zero weights, heaviest first (insertion into <= 4 slots).
    std::array<double, kMaxInfluences> w{};
    std::array<int, kMaxInfluences> joint{};
    int m = 0;
    for (int k = 0; k < kMaxInfluences; ++k) {
      const double wk = weights.weights(i, k);
      if (!(wk > 0)) continue;
      const int j = weights.joints(i, k);
      int at = 0;
      while (at < m && joint[at] != j) ++at;
      if (at < m)
        w[at] += wk;
      else
        w[m] = wk, joint[m++] = j;
    }
    for (int a = 1; a < m; ++a)
      for (int b = a; b > 0 && (w[b] > w[b - 1] || (w[b] == w[b - 1] && joint[b] < joint[b - 1]));
           --b) {
        std::swap(w[b], w[b - 1]);
        std::swap(joint[b], joint[b - 1]);
      }
    double total = 0;
    for (int k = 0; k < m; ++k) total += w[k];
    std::array<float, kMaxInfluences> f{};
    int kept = 0;
    for (int k = 0; k < m; ++k) {
      f[kept] = static_cast<float>(w[k] / total);
      if (f[kept] > 0) joint[kept++] = joint[k];  // a weight that rounds to 0 goes
    }
    // The validator sums in float32, slot by slot, and allows 2e-7 per non-zero weight:
    // put the rounding residue into the heaviest weight.
    for (int pass = 0; pass < 4 && kept > 0; ++pass) {
      float sum = 0;
      for (int k = 0; k < kept; ++k) sum += f[k];
      const double residue = 1.0 - static_cast<double>(sum);
      if (std::abs(residue) <= 1e-7) break;
      f[0] = static_cast<float>(static_cast<double>(f[0]) + residue);
    }
    for (int k = 0; k < kept; ++k) {
      out.weights(i, k) = f[k];
      out.joints(i, k) = static_cast<std::uint16_t>(joint[k]);
    }
  }
  return out;
}

void export_rig_gltf(const Rig& rig, const std::filesystem::path& out,
                     const GltfExportOptions& options) {
  const GltfFormat format = resolve_gltf_format(out, options.format);
  if (auto problem = validate_rig(rig); !problem.empty())
    throw InputError(out.string(), "cannot export the rig: " + problem);
  if (rig.bind_mesh.num_vertices() == 0)
    throw InputError(out.string(), "cannot export a rig without vertices");
  const auto& F = rig.bind_mesh.F;
  if (F.size() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= rig.bind_mesh.num_vertices()))
    throw InputError(out.string(), "cannot export the rig: a face refers to a vertex out of range");
  if (!rig.bind_mesh.V.allFinite())
    throw InputError(out.string(), "cannot export the rig: a bind-mesh vertex is not finite");
  for (size_t k = 0; k < rig.frames.size(); ++k)
    for (const auto& g : rig.frames[k].global)
      if (!g.rotation.coeffs().allFinite() || !g.translation.allFinite() ||
          g.rotation.norm() < 1e-6)
        throw InputError(out.string(), "cannot export the rig: frame " + std::to_string(k) +
                                           " has a transform that is not finite or not a rotation");
  tinygltf::Model model;
  try {
    model = build_model(rig);
  } catch (const InputError& e) {
    throw InputError(out.string(), e.problem());
  }
  if (format == GltfFormat::kGlb)
    write_glb(model, out);
  else
    write_gltf_and_bin(std::move(model), out);
}

}  // namespace bsc

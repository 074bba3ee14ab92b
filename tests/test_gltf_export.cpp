// glTF export and import: round trips, what the file holds (read independently of
// tinygltf, from the JSON and the .bin), skin attribute quantisation, bone layout, errors.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>

#include "errors.h"
#include "gltf_bones.h"
#include "gltf_export.h"
#include "gltf_import.h"
#include "synthetic_rig.h"
#include "test_support.h"

namespace bsc {
namespace {

// A .gltf + .bin read with nlohmann only, to check the file rather than our own reader.
struct GltfFile {
  nlohmann::json json;
  std::string bin;

  explicit GltfFile(const std::filesystem::path& gltf) {
    json = nlohmann::json::parse(test::read_text(gltf));
    std::string name;  // the URI, percent-decoded
    const std::string uri = json["buffers"][0]["uri"];
    for (size_t i = 0; i < uri.size(); ++i)
      if (uri[i] == '%' && i + 2 < uri.size())
        name += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16)), i += 2;
      else
        name += uri[i];
    bin = test::read_text(gltf.parent_path() / name);
  }
  std::vector<float> floats(int accessor) const {
    const auto& a = json["accessors"][accessor];
    EXPECT_EQ(a["componentType"], 5126);
    const auto& view = json["bufferViews"][a["bufferView"].get<int>()];
    const size_t offset = view.value("byteOffset", 0) + a.value("byteOffset", 0);
    const std::map<std::string, int> width{{"SCALAR", 1}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}};
    std::vector<float> out(a["count"].get<size_t>() * width.at(a["type"]));
    std::memcpy(out.data(), bin.data() + offset, out.size() * sizeof(float));
    return out;
  }
};

void expect_same_rig(const Rig& a, const Rig& b, double tolerance) {
  ASSERT_EQ(a.bind_mesh.num_vertices(), b.bind_mesh.num_vertices());
  EXPECT_LE((a.bind_mesh.V - b.bind_mesh.V).cwiseAbs().maxCoeff(), tolerance)
      << "vertex order or positions";
  EXPECT_TRUE(a.bind_mesh.F == b.bind_mesh.F);
  ASSERT_EQ(a.skeleton.size(), b.skeleton.size());
  for (int j = 0; j < a.skeleton.size(); ++j) {
    EXPECT_EQ(a.skeleton.joints[j].name, b.skeleton.joints[j].name);
    EXPECT_EQ(a.skeleton.joints[j].parent, b.skeleton.joints[j].parent);
    EXPECT_LE((a.skeleton.joints[j].position - b.skeleton.joints[j].position).norm(), tolerance);
  }
  for (int i = 0; i < a.weights.num_vertices(); ++i)
    for (int j = 0; j < a.skeleton.size(); ++j) {  // same weight per joint, in any slot order
      double wa = 0, wb = 0;
      for (int k = 0; k < kMaxInfluences; ++k) {
        if (a.weights.joints(i, k) == j) wa += a.weights.weights(i, k);
        if (b.weights.joints(i, k) == j) wb += b.weights.weights(i, k);
      }
      ASSERT_NEAR(wa, wb, 1e-6) << "vertex " << i << " joint " << j;
    }
  EXPECT_EQ(a.source_file, b.source_file);
  EXPECT_NEAR(a.fps, b.fps, 1e-9);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t k = 0; k < a.frames.size(); ++k) {
    EXPECT_EQ(a.frames[k].file, b.frames[k].file);
    for (int j = 0; j < a.skeleton.size(); ++j) {
      const auto& ga = a.frames[k].global[j];
      const auto& gb = b.frames[k].global[j];
      EXPECT_LE(ga.rotation.angularDistance(gb.rotation), 1e-5) << "frame " << k << " joint " << j;
      EXPECT_LE((ga.translation - gb.translation).norm(), 10 * tolerance)
          << "frame " << k << " joint " << j;
    }
  }
  EXPECT_LE(test::max_skinning_difference(a, b), 1e-5 * bounding_box(a.bind_mesh.V).diagonal());
}

Rig tree_rig(int depth, int frames) {
  return test::capsule_tree_rig(test::binary_tree_skeleton(depth), frames, 24, 3, 6);
}

TEST(GltfExport, GlbRoundTripKeepsTheRig) {
  test::TempDir dir;
  const Rig rig = test::capsule_chain_rig(5, 12);
  export_rig_gltf(rig, dir / "rig.glb");
  const std::string bytes = test::read_text(dir / "rig.glb");
  ASSERT_GE(bytes.size(), 12u);
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
  expect_same_rig(rig, import_rig_gltf(dir / "rig.glb"), 1e-6);
}

TEST(GltfExport, GltfAndBinRoundTripKeepsTheRig) {
  test::TempDir dir;
  const Rig rig = test::capsule_tree_rig(test::chain_skeleton(6), 20, 25);
  export_rig_gltf(rig, dir / "my rig.gltf");
  EXPECT_TRUE(std::filesystem::exists(dir / "my rig.bin"));
  const GltfFile file(dir / "my rig.gltf");
  EXPECT_EQ(file.json["buffers"][0]["uri"], "my%20rig.bin");
  EXPECT_EQ(file.json["buffers"][0]["byteLength"].get<size_t>(), file.bin.size());
  expect_same_rig(rig, import_rig_gltf(dir / "my rig.gltf"), 1e-6);
}

// Helper bones (helper_bones.h) come back as helpers, after the skeleton's joints, and get
// no end of their own; the skeleton's bones still aim at their skeleton children.
TEST(GltfExport, HelperBonesRoundTripAsHelpersWithoutEnds) {
  test::TempDir dir;
  Rig rig = test::capsule_chain_rig(5, 12);
  const int J = rig.skeleton.size();
  const BoneLayout plain = bone_layout(rig);
  Joint helper;
  helper.name = "j2_helper_0";
  helper.parent = 2;
  helper.helper = true;
  helper.position = rig.skeleton.joints[2].position + Eigen::Vector3d(0.05, 0, 0);
  rig.skeleton.joints.push_back(helper);
  for (auto& frame : rig.frames) {
    const RigidTransform& carrier = frame.global[2];
    RigidTransform g;
    g.rotation =
        carrier.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
    g.translation = carrier.apply(helper.position - rig.skeleton.joints[2].position);
    frame.global.push_back(g);
  }
  int shared = 0;
  for (int i = 0; i < rig.weights.num_vertices(); ++i)
    for (int k = 0; k < kMaxInfluences; ++k) {
      if (rig.weights.joints(i, k) != 2 || rig.weights.weights(i, k) <= 0) continue;
      // The helper takes the smallest other slot, and half of joint 2's weight with it.
      int slot = k == 0 ? 1 : 0;
      for (int s = 0; s < kMaxInfluences; ++s)
        if (s != k && rig.weights.weights(i, s) < rig.weights.weights(i, slot)) slot = s;
      const double total = rig.weights.weights(i, k) + rig.weights.weights(i, slot);
      rig.weights.joints(i, slot) = J;
      rig.weights.weights(i, slot) = 0.5 * total;
      rig.weights.weights(i, k) = 0.5 * total;
      ++shared;
      break;
    }
  ASSERT_GT(shared, 10);
  ASSERT_EQ(validate_rig(rig), "");
  export_rig_gltf(rig, dir / "rig.glb");
  const Rig back = import_rig_gltf(dir / "rig.glb");
  expect_same_rig(rig, back, 1e-6);
  EXPECT_EQ(back.skeleton.skeleton_size(), J);
  for (int j = 0; j < back.skeleton.size(); ++j)
    EXPECT_EQ(back.skeleton.joints[j].helper, j >= J) << j;
  const BoneLayout layout = bone_layout(rig);
  ASSERT_EQ(layout.ends.size(), plain.ends.size());
  for (size_t e = 0; e < layout.ends.size(); ++e)
    EXPECT_EQ(layout.ends[e].joint, plain.ends[e].joint);
  for (int j = 0; j < J; ++j)
    EXPECT_LE(layout.bind_rotation[j].angularDistance(plain.bind_rotation[j]), 1e-12) << j;
  EXPECT_LE(layout.bind_rotation[J].angularDistance(layout.bind_rotation[2]), 1e-12);
}

TEST(GltfExport, LargeTreesRoundTripWithByteAndShortJoints) {
  test::TempDir dir;
  for (int depth : {7, 8}) {  // 127 joints (+64 ends: bytes), 255 joints (+128 ends: shorts)
    const Rig rig = tree_rig(depth, 6);
    const auto path = dir / ("tree" + std::to_string(depth) + ".gltf");
    export_rig_gltf(rig, path);
    const GltfFile file(path);
    const auto& prim = file.json["meshes"][0]["primitives"][0];
    const int skin_joints = static_cast<int>(file.json["skins"][0]["joints"].size());
    EXPECT_EQ(skin_joints, rig.skeleton.size() + (rig.skeleton.size() + 1) / 2);
    EXPECT_EQ(file.json["accessors"][prim["attributes"]["JOINTS_0"].get<int>()]["componentType"],
              skin_joints <= 256 ? 5121 : 5123);
    expect_same_rig(rig, import_rig_gltf(path), 1e-6);
  }
}

TEST(GltfExport, SingleBoneAndFrameCountsZeroAndOne) {
  test::TempDir dir;
  for (int frames : {0, 1, 7}) {
    const Rig rig = test::single_bone_rig(frames);
    export_rig_gltf(rig, dir / "one.glb");
    expect_same_rig(rig, import_rig_gltf(dir / "one.glb"), 1e-6);
  }
}

// A rig whose bind mesh is `mesh`, every vertex on one joint, two frames.
Rig one_joint_rig_on(const Mesh& mesh) {
  Rig rig = test::single_bone_rig(2);
  rig.bind_mesh = mesh;
  const int n = mesh.num_vertices();
  rig.weights.joints.setZero(n, kMaxInfluences);
  rig.weights.weights.setZero(n, kMaxInfluences);
  rig.weights.weights.col(0).setOnes();
  return rig;
}

TEST(GltfExport, LargeMeshesUse32BitIndicesAndPointSetsPoints) {
  test::TempDir dir;
  const Rig large = one_joint_rig_on(test::grid(264, 2.0));  // 70,225 vertices
  export_rig_gltf(large, dir / "large.gltf");
  const GltfFile file(dir / "large.gltf");
  const auto& prim = file.json["meshes"][0]["primitives"][0];
  EXPECT_EQ(file.json["accessors"][prim["indices"].get<int>()]["componentType"], 5125);
  expect_same_rig(large, import_rig_gltf(dir / "large.gltf"), 1e-6);

  Mesh points = test::icosphere(2);
  points.F.resize(0, 3);
  const Rig cloud = one_joint_rig_on(points);
  export_rig_gltf(cloud, dir / "points.gltf");
  const GltfFile point_file(dir / "points.gltf");
  EXPECT_EQ(point_file.json["meshes"][0]["primitives"][0]["mode"], 0);
  expect_same_rig(cloud, import_rig_gltf(dir / "points.gltf"), 1e-6);
}

TEST(GltfExport, FileHoldsWhatClientsNeed) {
  test::TempDir dir;
  const Rig rig = test::capsule_chain_rig(4, 9, 30);
  export_rig_gltf(rig, dir / "rig.gltf");
  const GltfFile file(dir / "rig.gltf");
  const auto& j = file.json;
  EXPECT_EQ(j["asset"]["version"], "2.0");
  EXPECT_EQ(j["asset"]["generator"], std::string("BSC Rig ") + BSC_VERSION);
  EXPECT_EQ(j["asset"]["extras"]["source"], rig.source_file);
  ASSERT_EQ(j["asset"]["extras"]["frames"].size(), rig.frames.size());
  EXPECT_EQ(j["asset"]["extras"]["frames"][3], rig.frames[3].file);

  // One vertex per source vertex, in order; POSITION bounds.
  const auto& prim = j["meshes"][0]["primitives"][0];
  const int position = prim["attributes"]["POSITION"];
  const auto p = file.floats(position);
  ASSERT_EQ(p.size(), 3u * rig.bind_mesh.num_vertices());
  for (int i = 0; i < rig.bind_mesh.num_vertices(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(p[3 * i + c], static_cast<float>(rig.bind_mesh.V(i, c)));
  EXPECT_TRUE(j["accessors"][position].contains("min") && j["accessors"][position].contains("max"));
  EXPECT_TRUE(prim["attributes"].contains("NORMAL"));

  // The skinned mesh node: a scene root without a transform.
  int mesh_node = -1;
  for (size_t n = 0; n < j["nodes"].size(); ++n)
    if (j["nodes"][n].contains("mesh")) mesh_node = static_cast<int>(n);
  ASSERT_GE(mesh_node, 0);
  const auto& node = j["nodes"][mesh_node];
  EXPECT_TRUE(node.contains("skin"));
  EXPECT_FALSE(node.contains("translation") || node.contains("rotation") ||
               node.contains("scale") || node.contains("matrix"));
  const auto& roots = j["scenes"][0]["nodes"];
  EXPECT_NE(std::find(roots.begin(), roots.end(), mesh_node), roots.end());

  // Joint names; the leaf end is a skin joint child of the leaf.
  const auto& skin = j["skins"][0];
  ASSERT_EQ(skin["joints"].size(), 5u);
  for (int b = 0; b < 4; ++b)
    EXPECT_EQ(j["nodes"][skin["joints"][b].get<int>()]["name"], rig.skeleton.joints[b].name);
  const int end = skin["joints"][4];
  EXPECT_EQ(j["nodes"][end]["name"], "bone_3_end");
  const auto& leaf_children = j["nodes"][skin["joints"][3].get<int>()]["children"];
  EXPECT_NE(std::find(leaf_children.begin(), leaf_children.end(), end), leaf_children.end());

  // One animation, a translation and a rotation channel per joint, LINEAR, t_k = k / fps,
  // unit quaternions without sign flips between keys.
  ASSERT_EQ(j["animations"].size(), 1u);
  const auto& animation = j["animations"][0];
  EXPECT_EQ(animation["channels"].size(), 2u * rig.skeleton.size());
  for (const auto& channel : animation["channels"]) {
    const auto& sampler = animation["samplers"][channel["sampler"].get<int>()];
    EXPECT_EQ(sampler["interpolation"], "LINEAR");
    const auto& input = j["accessors"][sampler["input"].get<int>()];
    EXPECT_TRUE(input.contains("min") && input.contains("max"));
    const auto t = file.floats(sampler["input"]);
    ASSERT_EQ(t.size(), rig.frames.size());
    for (size_t k = 0; k < t.size(); ++k) EXPECT_EQ(t[k], static_cast<float>(k / rig.fps));
    if (channel["target"]["path"] == "rotation") {
      const auto q = file.floats(sampler["output"]);
      for (size_t k = 0; k < t.size(); ++k) {
        const Eigen::Vector4d qk(q[4 * k], q[4 * k + 1], q[4 * k + 2], q[4 * k + 3]);
        EXPECT_NEAR(qk.norm(), 1.0, 1e-6);
        if (k > 0) {
          const Eigen::Vector4d prev(q[4 * k - 4], q[4 * k - 3], q[4 * k - 2], q[4 * k - 1]);
          EXPECT_GE(qk.dot(prev), 0) << "sign flip at key " << k;
        }
      }
    }
  }
}

TEST(GltfExport, QuaternionSignsStayContinuousThroughFullTurns) {
  // A joint spinning through 720 degrees: the rig's quaternions change sign on the way.
  Rig rig = test::single_bone_rig(0);
  for (int k = 0; k < 40; ++k) {
    const double angle = 4 * M_PI * k / 39;
    RigFrame f;
    f.file = "spin";
    Eigen::Quaterniond q(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()));
    if (k % 3 == 0) q.coeffs() = -q.coeffs();  // the same rotation, the other sign
    f.global.push_back({q, Eigen::Vector3d::Zero()});
    rig.frames.push_back(f);
  }
  test::TempDir dir;
  export_rig_gltf(rig, dir / "spin.gltf");
  const GltfFile file(dir / "spin.gltf");
  const auto& animation = file.json["animations"][0];
  for (const auto& channel : animation["channels"]) {
    if (channel["target"]["path"] != "rotation") continue;
    const auto q = file.floats(animation["samplers"][channel["sampler"].get<int>()]["output"]);
    for (size_t k = 1; k < q.size() / 4; ++k) {
      double dot = 0;
      for (int c = 0; c < 4; ++c) dot += q[4 * k + c] * q[4 * k - 4 + c];
      EXPECT_GT(dot, 0.9) << "key " << k;  // neighbouring keys 18 degrees apart
    }
  }
  expect_same_rig(rig, import_rig_gltf(dir / "spin.gltf"), 1e-6);
}

TEST(GltfExport, SkinAttributesSumToOneInFloatAsTheValidatorChecks) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 20000;
  SkinWeights w;
  w.joints.resize(n, 4);
  w.weights.resize(n, 4);
  for (int i = 0; i < n; ++i) {
    double sum = 0;
    for (int k = 0; k < 4; ++k) {
      w.joints(i, k) = static_cast<int>(u(rng) * 6);                               // repeats happen
      w.weights(i, k) = i % 5 == 0 && k == 3 ? 0.0 : std::pow(u(rng), 3 + i % 7);  // tiny ones too
      if (i % 11 == 0) w.weights(i, k) = 1.0 / 3.0;
      sum += w.weights(i, k);
    }
    w.weights.row(i) /= sum;
  }
  const auto a = gltf_skin_attributes(w);
  for (int i = 0; i < n; ++i) {
    float running = 0;  // the validator's float32 running sum and tolerance
    int nonzero = 0;
    for (int k = 0; k < 4; ++k) {
      const float wk = a.weights(i, k);
      ASSERT_GE(wk, 0.0f);
      if (wk == 0) {
        EXPECT_EQ(a.joints(i, k), 0) << "zero weight with a joint";
        continue;
      }
      running += wk;
      ++nonzero;
      for (int l = 0; l < k; ++l) EXPECT_NE(a.joints(i, l), a.joints(i, k)) << "joint repeated";
      if (k > 0) {
        EXPECT_LE(wk, a.weights(i, k - 1)) << "not heaviest first";
      }
    }
    ASSERT_LE(std::abs(static_cast<double>(running) - 1.0), 2e-7 * nonzero) << "vertex " << i;
    for (int j = 0; j < 6; ++j) {  // the same weight per joint as the input
      double in = 0, out = 0;
      for (int k = 0; k < 4; ++k) {
        if (w.joints(i, k) == j) in += w.weights(i, k);
        if (a.weights(i, k) > 0 && a.joints(i, k) == j) out += a.weights(i, k);
      }
      ASSERT_NEAR(in, out, 1e-6);
    }
  }
}

TEST(GltfBones, BonesPointAtTheirChildrenAndLeavesGetEnds) {
  const Rig rig = test::capsule_tree_rig(test::binary_tree_skeleton(4), 1, 24);
  const BoneLayout layout = bone_layout(rig);
  const auto children = rig.skeleton.children();
  ASSERT_EQ(layout.ends.size(), 8u);
  for (int j = 0; j < rig.skeleton.size(); ++j) {
    const Eigen::Vector3d y = layout.bind_rotation[j] * Eigen::Vector3d::UnitY();
    EXPECT_NEAR(layout.bind_rotation[j].norm(), 1.0, 1e-12);
    Eigen::Vector3d aim = Eigen::Vector3d::Zero();
    for (int c : children[j])
      aim += rig.skeleton.joints[c].position - rig.skeleton.joints[j].position;
    if (children[j].empty()) {
      const auto end = std::find_if(layout.ends.begin(), layout.ends.end(),
                                    [&](const BoneEnd& e) { return e.joint == j; });
      ASSERT_NE(end, layout.ends.end());
      EXPECT_EQ(end->name, rig.skeleton.joints[j].name + "_end");
      aim = end->position - rig.skeleton.joints[j].position;
      // The leaf's cap extends half the incoming bone past the leaf: the end reaches its tip.
      const Eigen::Vector3d incoming = rig.skeleton.joints[j].position -
                                       rig.skeleton.joints[rig.skeleton.joints[j].parent].position;
      EXPECT_GT(aim.norm(), 0.5 * incoming.norm());
      EXPECT_GT(aim.normalized().dot(incoming.normalized()), 0.95);
    }
    EXPECT_GT(y.dot(aim.normalized()), 1 - 1e-9) << "joint " << j;
  }
}

TEST(GltfBones, RollIsCarriedDownTheChain) {
  // Parallel transport: the turn from a parent's frame to its child's is about an axis
  // perpendicular to the parent's bone, so there is no twist about the bone.
  const Rig rig = test::capsule_tree_rig(test::chain_skeleton(8), 1, 24);
  const BoneLayout layout = bone_layout(rig);
  for (int j = 1; j < rig.skeleton.size(); ++j) {
    const int p = rig.skeleton.joints[j].parent;
    const Eigen::AngleAxisd turn(layout.bind_rotation[j] * layout.bind_rotation[p].conjugate());
    if (turn.angle() < 1e-9) continue;
    EXPECT_NEAR(turn.axis().dot(layout.bind_rotation[p] * Eigen::Vector3d::UnitY()), 0, 1e-9);
  }
}

TEST(GltfBones, SingleJointGetsAnEndAlongItsMesh) {
  const Rig rig = test::single_bone_rig(1);
  const BoneLayout layout = bone_layout(rig);
  ASSERT_EQ(layout.ends.size(), 1u);
  // Capsule from y = -0.2 to 1.2 above a joint at the origin: the end is at its top.
  EXPECT_LE((layout.ends[0].position - Eigen::Vector3d(0, 1.2, 0)).norm(), 1e-9);
}

TEST(GltfExport, RejectsBadRigsAndFormatsWithoutTouchingTheOldFile) {
  test::TempDir dir;
  const Rig good = test::capsule_chain_rig(3, 4);
  export_rig_gltf(good, dir / "rig.glb");
  const std::string before = test::read_text(dir / "rig.glb");

  Rig bad = good;
  bad.weights.weights(0, 0) = -1;
  EXPECT_THROW(export_rig_gltf(bad, dir / "rig.glb"), InputError);
  bad = good;
  bad.frames[1].global.pop_back();
  EXPECT_THROW(export_rig_gltf(bad, dir / "rig.glb"), InputError);
  bad = good;
  bad.bind_mesh.F(0, 1) = bad.bind_mesh.num_vertices();
  EXPECT_THROW(export_rig_gltf(bad, dir / "rig.glb"), InputError);
  bad = good;
  bad.bind_mesh.V(3, 1) = std::nan("");
  EXPECT_THROW(export_rig_gltf(bad, dir / "rig.glb"), InputError);
  bad = good;
  bad.frames[2].global[1].translation.x() = INFINITY;
  EXPECT_THROW(export_rig_gltf(bad, dir / "rig.glb"), InputError);
  bad = good;
  bad.fps = 0;
  EXPECT_THROW(export_rig_gltf(bad, dir / "rig.glb"), InputError);
  EXPECT_THROW(export_rig_gltf(good, dir / "rig.glb", {GltfFormat::kGltf}), InputError);
  EXPECT_THROW(export_rig_gltf(good, dir / "rig.gltf", {GltfFormat::kGlb}), InputError);
  EXPECT_THROW(export_rig_gltf(good, dir / "no-such-dir" / "rig.glb"), InputError);
  EXPECT_EQ(test::read_text(dir / "rig.glb"), before);
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1) << "a temporary file was left behind";

  // Replacing an existing .gltf + .bin pair leaves a consistent pair.
  export_rig_gltf(good, dir / "pair.gltf");
  const Rig other = test::capsule_chain_rig(6, 9);
  export_rig_gltf(other, dir / "pair.gltf");
  expect_same_rig(other, import_rig_gltf(dir / "pair.gltf"), 1e-6);
}

// `glb` rebuilt with its JSON edited and its BIN chunk header claiming `bin_extra` bytes
// more than the file holds (the chunk still within the GLB header's total length, which
// tinygltf 2.7 checks without the chunk's own 8-byte header).
std::string rebuilt_glb(const std::string& glb, const std::function<void(nlohmann::json&)>& edit,
                        std::uint32_t bin_extra = 0) {
  auto word = [&](size_t at) {
    std::uint32_t v;
    std::memcpy(&v, glb.data() + at, 4);
    return v;
  };
  const std::uint32_t json_length = word(12);
  nlohmann::json json = nlohmann::json::parse(glb.substr(20, json_length));
  edit(json);
  std::string text = json.dump();
  text.resize((text.size() + 3) / 4 * 4, ' ');
  const std::string bin = glb.substr(20 + json_length + 8);
  auto put = [](std::string& out, std::uint32_t v) {
    out.append(reinterpret_cast<const char*>(&v), 4);
  };
  std::string out = "glTF";
  put(out, 2);
  put(out, static_cast<std::uint32_t>(20 + text.size() + 8 + bin.size()));
  put(out, static_cast<std::uint32_t>(text.size()));
  put(out, 0x4E4F534A);  // JSON
  out += text;
  put(out, static_cast<std::uint32_t>(bin.size() + bin_extra));
  put(out, 0x004E4942);  // BIN
  return out + bin;
}

TEST(GltfImport, BadFilesAreInputErrorsNamingTheFile) {
  test::TempDir dir;
  const Rig rig = test::capsule_chain_rig(3, 4);
  export_rig_gltf(rig, dir / "rig.glb");
  const std::string glb = test::read_text(dir / "rig.glb");
  test::write_text(dir / "truncated.glb", glb.substr(0, glb.size() / 2));
  test::write_text(dir / "garbage.glb", "this is not glTF at all");
  test::write_text(dir / "empty.gltf", "");
  test::write_text(dir / "no_skin.gltf",
                   R"({"asset": {"version": "2.0"}, "nodes": [{"name": "a"}]})");
  test::write_text(
      dir / "cycle.gltf",
      R"({"asset": {"version": "2.0"}, "nodes": [{"children": [1]}, {"children": [0]}]})");
  // The buffer as long as the BIN chunk claims, 8 bytes past the file's end.
  test::write_text(dir / "bin_past_end.glb", rebuilt_glb(
                                                 glb,
                                                 [](nlohmann::json& json) {
                                                   auto& length = json["buffers"][0]["byteLength"];
                                                   length = length.get<std::uint32_t>() + 8;
                                                 },
                                                 8));
  // Rebuilt as it was, the file is good: only the 8 bytes make it bad.
  test::write_text(dir / "rebuilt.glb", rebuilt_glb(glb, [](nlohmann::json&) {}));
  ASSERT_NO_THROW(import_rig_gltf(dir / "rebuilt.glb"));
  export_rig_gltf(rig, dir / "lost_bin.gltf");
  std::filesystem::remove(dir / "lost_bin.bin");
  for (const std::string name :
       {"truncated.glb", "garbage.glb", "empty.gltf", "no_skin.gltf", "cycle.gltf", "lost_bin.gltf",
        "missing.glb", "bin_past_end.glb"}) {
    try {
      import_rig_gltf(dir / name);
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(import_rig_gltf(dir.path()), InputError);
}

// A rig needs no images: one that does not decode (or whose view tinygltf would hand the
// decoder unchecked) does not stop the rig from being read.
TEST(GltfImport, ImagesAreNotDecoded) {
  test::TempDir dir;
  const Rig rig = test::capsule_chain_rig(3, 4);
  export_rig_gltf(rig, dir / "rig.glb");
  test::write_text(
      dir / "image.glb", rebuilt_glb(test::read_text(dir / "rig.glb"), [](nlohmann::json& json) {
        json["bufferViews"].push_back({{"buffer", 0}, {"byteLength", 64}});
        json["images"] = {
            {{"bufferView", json["bufferViews"].size() - 1}, {"mimeType", "image/png"}}};
      }));
  expect_same_rig(rig, import_rig_gltf(dir / "image.glb"), 1e-6);
}

}  // namespace
}  // namespace bsc

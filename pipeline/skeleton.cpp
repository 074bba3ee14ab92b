#include "skeleton.h"

#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "atomic_file.h"
#include "errors.h"
#include "json_file.h"

namespace bsc {

int Skeleton::skeleton_size() const {
  int n = 0;
  while (n < size() && !joints[n].helper) ++n;
  return n;
}

Skeleton Skeleton::without_helpers() const {
  Skeleton out;
  out.joints.assign(joints.begin(), joints.begin() + skeleton_size());
  return out;
}

std::vector<int> Skeleton::parents() const {
  std::vector<int> p;
  p.reserve(joints.size());
  for (const auto& j : joints) p.push_back(j.parent);
  return p;
}

Vertices Skeleton::positions() const {
  Vertices P(joints.size(), 3);
  for (size_t i = 0; i < joints.size(); ++i) P.row(i) = joints[i].position.transpose();
  return P;
}

void Skeleton::set_positions(const Vertices& P) {
  for (size_t i = 0; i < joints.size(); ++i) joints[i].position = P.row(i).transpose();
}

std::vector<std::vector<int>> children_of(const std::vector<int>& parents) {
  const int n = static_cast<int>(parents.size());
  std::vector<std::vector<int>> c(n);
  for (int i = 0; i < n; ++i)
    if (parents[i] >= 0 && parents[i] < n) c[parents[i]].push_back(i);
  return c;
}

std::vector<int> root_first_order(const std::vector<int>& parents) {
  std::vector<int> order;
  const auto c = children_of(parents);
  for (size_t i = 0; i < parents.size(); ++i)
    if (parents[i] < 0) order.push_back(static_cast<int>(i));
  for (size_t k = 0; k < order.size(); ++k)
    for (int child : c[order[k]]) order.push_back(child);
  return order;
}

std::vector<std::vector<int>> Skeleton::children() const { return children_of(parents()); }

std::vector<int> Skeleton::topological_order() const { return root_first_order(parents()); }

std::string validate_hierarchy(const std::vector<int>& parents) {
  const int n = static_cast<int>(parents.size());
  if (n == 0) return "the skeleton has no joints";
  int roots = 0;
  for (int i = 0; i < n; ++i) {
    if (parents[i] < -1 || parents[i] >= n)
      return "joint " + std::to_string(i) + " has parent " + std::to_string(parents[i]) +
             ", out of range";
    if (parents[i] == i) return "joint " + std::to_string(i) + " is its own parent";
    if (parents[i] == -1) ++roots;
  }
  if (roots != 1)
    return "the skeleton needs exactly one root (parent -1), it has " + std::to_string(roots);
  // Walk up from every joint; more than n steps means a cycle.
  for (int i = 0; i < n; ++i) {
    int steps = 0;
    for (int j = i; j != -1; j = parents[j]) {
      if (++steps > n) return "the parent links form a cycle through joint " + std::to_string(i);
    }
  }
  return {};
}

Skeleton read_skeleton(const std::filesystem::path& path, std::vector<int>* vertex_joint) {
  const nlohmann::json j = read_json_file(path, "a skeleton file");
  auto fail = [&](const std::string& why) { throw InputError(path.string(), why); };
  if (!j.is_object() || !j.contains("joints") || !j["joints"].is_array())
    fail("expected an object with a \"joints\" array");
  Skeleton s;
  std::set<std::string> names;
  for (size_t i = 0; i < j["joints"].size(); ++i) {
    const auto& e = j["joints"][i];
    const std::string where = "joint " + std::to_string(i) + ": ";
    if (!e.is_object()) fail(where + "expected an object");
    Joint joint;
    if (!e.contains("name") || !e["name"].is_string()) fail(where + "needs a string \"name\"");
    joint.name = e["name"].get<std::string>();
    if (!names.insert(joint.name).second)
      fail(where + "the name '" + joint.name + "' is used twice");
    if (!e.contains("parent") || !e["parent"].is_number_integer())
      fail(where + "needs an integer \"parent\"");
    joint.parent = e["parent"].get<int>();
    if (!e.contains("position") || !e["position"].is_array() || e["position"].size() != 3)
      fail(where + "needs a \"position\" of three numbers");
    for (int k = 0; k < 3; ++k) {
      if (!e["position"][k].is_number()) fail(where + "\"position\" must hold numbers");
      joint.position[k] = e["position"][k].get<double>();
    }
    if (!joint.position.allFinite()) fail(where + "non-finite position");
    s.joints.push_back(std::move(joint));
  }
  if (auto problem = validate_hierarchy(s.parents()); !problem.empty()) fail(problem);
  if (vertex_joint) {
    vertex_joint->clear();
    if (j.contains("vertex_joint")) {
      if (!j["vertex_joint"].is_array()) fail("\"vertex_joint\" must be an array");
      for (const auto& v : j["vertex_joint"]) {
        if (!v.is_number_integer() || v.get<int>() < 0 || v.get<int>() >= s.size())
          fail("\"vertex_joint\" holds a value that is not a joint index");
        vertex_joint->push_back(v.get<int>());
      }
    }
  }
  return s;
}

std::string skeleton_to_json(const Skeleton& skeleton, const std::vector<int>* vertex_joint) {
  nlohmann::ordered_json j;
  auto& joints = j["joints"] = nlohmann::ordered_json::array();
  for (const auto& joint : skeleton.joints) {
    nlohmann::ordered_json e;
    e["name"] = joint.name;
    e["parent"] = joint.parent;
    e["position"] = {joint.position.x(), joint.position.y(), joint.position.z()};
    joints.push_back(e);
  }
  if (vertex_joint) j["vertex_joint"] = *vertex_joint;
  return j.dump(1) + "\n";
}

void write_skeleton(const std::filesystem::path& path, const Skeleton& skeleton,
                    const std::vector<int>* vertex_joint) {
  write_text_file_atomically(path, skeleton_to_json(skeleton, vertex_joint));
}

}  // namespace bsc

#include "rig_outputs.h"

#include "errors.h"
#include "json_file.h"
#include "skeleton.h"

namespace bsc {
namespace {

nlohmann::json rows_json(const Vertices& P) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < P.rows(); ++i) rows.push_back({P(i, 0), P(i, 1), P(i, 2)});
  return rows;
}

}  // namespace

nlohmann::json skeletons_json(const SourceResult& source,
                              const std::vector<std::shared_ptr<const FrameResult>>& frames,
                              const std::vector<Vertices>* positions, const Skeleton* rest) {
  nlohmann::ordered_json j;
  auto& joints = j["joints"] = nlohmann::ordered_json::array();
  for (const auto& joint : source.skeleton.joints) joints.push_back({{"name", joint.name}, {"parent", joint.parent}});
  j["source"] =
      rows_json(rest && rest->size() == source.skeleton.size() ? rest->positions()
                                                               : source.skeleton.positions());
  j["source_file"] = source.file;
  auto& list = j["frames"] = nlohmann::ordered_json::array();
  for (size_t k = 0; k < frames.size(); ++k) {
    const auto& f = frames[k];
    if (!f || !f->ok()) continue;
    nlohmann::ordered_json e;
    e["file"] = f->file;
    e["positions"] = rows_json(positions && (*positions)[k].rows() ? (*positions)[k] : f->joints);
    list.push_back(e);
  }
  return nlohmann::json(j);
}

SkeletonSequence read_skeletons_json(const std::filesystem::path& path) {
  const nlohmann::json j = read_json_file(path, "a skeletons.json file");
  SkeletonSequence s;
  auto read_rows = [&](const nlohmann::json& rows, size_t expected) {
    if (!rows.is_array() || rows.size() != expected) throw InputError(path.string(), "positions do not match the joints");
    Vertices P(expected, 3);
    for (size_t i = 0; i < expected; ++i) {
      if (!rows[i].is_array() || rows[i].size() != 3) throw InputError(path.string(), "a position is not [x, y, z]");
      for (int k = 0; k < 3; ++k) P(i, k) = rows[i][k].get<double>();
    }
    return P;
  };
  try {
    for (const auto& joint : j.at("joints")) {
      s.names.push_back(joint.at("name").get<std::string>());
      const auto& parent = joint.at("parent");
      if (!parent.is_number_integer() || parent.get<long long>() < -1 || parent.get<long long>() > 1'000'000)
        throw InputError(path.string(), "a joint's \"parent\" is not a joint index");
      s.parents.push_back(parent.get<int>());
    }
    s.source = read_rows(j.at("source"), s.names.size());
    if (j.contains("source_file")) s.source_file = j["source_file"].get<std::string>();
    for (const auto& f : j.at("frames")) {
      s.files.push_back(f.at("file").get<std::string>());
      s.frames.push_back(read_rows(f.at("positions"), s.names.size()));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), std::string("not a skeletons.json file: ") + e.what());
  }
  // Readers index parents: a bad hierarchy is refused here, not met later.
  if (auto problem = validate_hierarchy(s.parents); !problem.empty()) throw InputError(path.string(), problem);
  return s;
}

}  // namespace bsc

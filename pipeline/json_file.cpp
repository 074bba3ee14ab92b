#include "json_file.h"

#include <fstream>

#include "errors.h"

namespace bsc {

nlohmann::json read_json_file(const std::filesystem::path& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path.string(), "no such file");
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path.string(), "is a directory, not " + what);
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "cannot open the file for reading");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace bsc

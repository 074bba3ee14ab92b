#pragma once
// Reading a whole JSON file with the project's input errors.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace bsc {

// The parsed file. Throws InputError naming the file when it does not exist, is a
// directory (`what` says what it should have been: "a skeleton file"), cannot be opened or
// is not valid JSON.
nlohmann::json read_json_file(const std::filesystem::path& path, const std::string& what);

}  // namespace bsc

// Reading JSON inputs: every failure is an InputError that names the file and the problem.
#include <gtest/gtest.h>

#include <filesystem>

#include "errors.h"
#include "json_file.h"
#include "rig_outputs.h"
#include "test_support.h"

namespace bsc {
namespace {

// The message of the InputError `read` throws, or "" when it throws none.
template <class Read>
std::string input_error_of(Read read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(JsonFile, MissingDirectoryAndMalformedFilesAreInputErrorsNamingTheFile) {
  test::TempDir dir;
  const auto missing = dir / "missing.json";
  const auto folder = dir / "folder.json";
  const auto broken = dir / "broken.json";
  std::filesystem::create_directory(folder);
  test::write_text(broken, "{\"joints\": [");
  const struct {
    std::filesystem::path path;
    std::string problem;
  } cases[] = {{missing, "no such file"},
               {folder, "is a directory, not a skeletons.json file"},
               {broken, "not valid JSON"}};
  for (const auto& c : cases) {
    const std::string message = input_error_of([&] { (void)read_skeletons_json(c.path); });
    EXPECT_NE(message.find(c.path.string()), std::string::npos) << message;
    EXPECT_NE(message.find(c.problem), std::string::npos) << message;
  }
}

TEST(JsonFile, AValidFileIsParsed) {
  test::TempDir dir;
  const auto file = dir / "ok.json";
  test::write_text(file, "{\"a\": [1, 2, 3]}");
  const auto j = read_json_file(file, "a test file");
  ASSERT_TRUE(j.contains("a"));
  EXPECT_EQ(j["a"].size(), 3u);
}

}  // namespace
}  // namespace bsc

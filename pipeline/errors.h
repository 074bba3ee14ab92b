#pragma once
// Error types shared by every stage. The command line maps them to exit codes:
// InputError -> 2 (bad input or usage), anything else -> 1 (internal failure).
#include <cctype>
#include <stdexcept>
#include <string>
#include <string_view>

namespace bsc {

// Bad input: a file that cannot be used, named together with the problem.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& problem)
      : std::runtime_error(file.empty() ? problem : file + ": " + problem),
        file_(file),
        problem_(problem) {}
  const std::string& file() const { return file_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string problem_;
};

// A token of a file for a message, in quotes: printable characters only, and at most 24 of
// them (junk files hold any bytes).
inline std::string quoted_token(std::string_view token) {
  std::string out = "'";
  for (char c : token.substr(0, 24)) out += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  return out + (token.size() > 24 ? "...'" : "'");
}

// Raised from inside a stage when the caller's cancel flag was set.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

}  // namespace bsc

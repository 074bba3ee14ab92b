#pragma once
// Error types shared by every stage. The command line maps them to exit codes:
// InputError -> 2 (bad input or usage), anything else -> 1 (internal failure).
#include <stdexcept>
#include <string>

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

// Raised from inside a stage when the caller's cancel flag was set.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

}  // namespace bsc

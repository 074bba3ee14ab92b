#pragma once
// A pose sequence: files given as a directory, a glob or a list, in natural order.
#include <filesystem>
#include <string>
#include <vector>

#include "validation.h"

namespace bsc {

// Natural order: digit runs compare by value, so "mesh_2" < "mesh_10".
bool natural_less(const std::string& a, const std::string& b);

// Expands each argument (a directory: its mesh files; a pattern with * ? [: its matches;
// otherwise a file) and sorts the result in natural order unless keep_order is set.
// Throws InputError when an argument matches nothing.
std::vector<std::filesystem::path> expand_sequence(const std::vector<std::string>& arguments,
                                                   bool keep_order = false);

struct SequenceFrame {
  std::filesystem::path path;
  LoadedMesh loaded;     // valid when error is empty
  std::string error;     // the InputError message when this frame could not be loaded
};

// Loads every file on `threads` threads (0 = all cores). A bad frame does not stop the
// others: its error is recorded in its entry.
std::vector<SequenceFrame> load_sequence(const std::vector<std::filesystem::path>& files,
                                         const LoadOptions& options, int threads = 0);

}  // namespace bsc

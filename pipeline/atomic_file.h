#pragma once
// Output files are written to a temporary file beside the target and renamed into place,
// so a good file is never half-overwritten (a crash or kill leaves at most a stray
// temporary, never a truncated result).
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

namespace bsc {

// Calls write(out) on a stream to a temporary file in the target's directory, checks
// that every byte reached the disk, then renames it over `path`. When `path` exists and
// is not a regular file (a device such as /dev/null or /dev/full, a pipe), writes to it
// directly instead. Throws InputError naming the path when it cannot be written.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write,
                           bool binary = false);

void write_text_file_atomically(const std::filesystem::path& path, const std::string& text);

// Removes temporary files that write_file_atomically has open; async-signal-safe, for
// a signal handler that is about to end the process.
void remove_pending_temporary_files_from_signal_handler();

// Creates `dir` (and parents) if needed; throws InputError when that fails or when it
// exists and is not a writable directory.
void ensure_output_directory(const std::filesystem::path& dir);

}  // namespace bsc

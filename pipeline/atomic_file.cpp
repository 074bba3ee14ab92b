#include "atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>

#include "errors.h"

namespace bsc {
namespace {

// Fixed-size registry of temporary paths, readable from a signal handler.
constexpr int kMaxPending = 16;
constexpr int kMaxPath = 4096;
struct PendingSlot {
  std::atomic<bool> used{false};
  char path[kMaxPath];
};
std::array<PendingSlot, kMaxPending> pending_slots;

int register_pending(const std::string& path) {
  if (path.size() + 1 > kMaxPath) return -1;
  for (int i = 0; i < kMaxPending; ++i) {
    bool expected = false;
    if (pending_slots[i].used.load() == false) {
      std::memcpy(pending_slots[i].path, path.c_str(), path.size() + 1);
      if (pending_slots[i].used.compare_exchange_strong(expected, true)) return i;
    }
  }
  return -1;
}

void unregister_pending(int slot) {
  if (slot >= 0) pending_slots[slot].used.store(false);
}

std::string random_suffix() {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  static const char* digits = "0123456789abcdef";
  std::string s(8, '0');
  for (char& c : s) c = digits[rng() % 16];
  return s;
}

}  // namespace

void remove_pending_temporary_files_from_signal_handler() {
  for (auto& slot : pending_slots) {
    if (slot.used.load()) ::unlink(slot.path);
  }
}

void ensure_output_directory(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec)) {
    if (!std::filesystem::is_directory(dir, ec))
      throw InputError(dir.string(), "exists and is not a directory");
  } else if (!std::filesystem::create_directories(dir, ec) || ec) {
    throw InputError(dir.string(), "cannot create the output directory: " + ec.message());
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(dir.string(), "the output directory is not writable");
}

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write, bool binary) {
  const auto mode = std::ios::out | std::ios::trunc | (binary ? std::ios::binary : std::ios::openmode{});
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::exists(status) && std::filesystem::is_directory(status))
    throw InputError(path.string(), "is a directory, cannot write a file there");

  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    std::ofstream out(path, mode);
    if (!out) throw InputError(path.string(), std::string("cannot open for writing: ") + std::strerror(errno));
    write(out);
    out.flush();
    if (!out) throw InputError(path.string(), "writing failed (device full or not writable)");
    return;
  }

  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::string temp_name = ".";
  temp_name += path.filename().string();
  temp_name += ".tmp-";
  temp_name += random_suffix();
  const std::filesystem::path temp = dir / temp_name;
  const int slot = register_pending(temp.string());
  auto fail = [&](const std::string& why) {
    std::filesystem::remove(temp, ec);
    unregister_pending(slot);
    throw InputError(path.string(), why);
  };
  {
    std::ofstream out(temp, mode);
    if (!out) fail(std::string("cannot create a file in ") + dir.string() + ": " + std::strerror(errno));
    try {
      write(out);
    } catch (...) {
      out.close();
      std::filesystem::remove(temp, ec);
      unregister_pending(slot);
      throw;
    }
    out.flush();
    if (!out) fail("writing failed (disk full or not writable)");
  }
  // Make the bytes durable before the rename publishes them.
  const int fd = ::open(temp.c_str(), O_RDONLY);
  if (fd >= 0) {
    const bool synced = ::fsync(fd) == 0;
    ::close(fd);
    if (!synced) fail(std::string("cannot flush to disk: ") + std::strerror(errno));
  }
  std::filesystem::rename(temp, path, ec);
  if (ec) fail("cannot replace the file: " + ec.message());
  unregister_pending(slot);
}

void write_text_file_atomically(const std::filesystem::path& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace bsc

#pragma once
// The fuzzers hand their input to the readers through a file (the readers take paths): one
// file per process, in /dev/shm when it exists (no disk I/O), rewritten for every input and
// removed at exit.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace bsc::fuzz {

inline const std::filesystem::path& input_path(const std::string& extension) {
  static const std::filesystem::path path = [&] {
    std::error_code ec;
    const std::filesystem::path dir = std::filesystem::is_directory("/dev/shm", ec)
                                          ? std::filesystem::path("/dev/shm")
                                          : std::filesystem::temp_directory_path();
    auto p = dir / ("bsc-fuzz-" + std::to_string(::getpid()) + "." + extension);
    std::atexit([] { std::remove(input_path("").c_str()); });
    return p;
  }();
  return path;
}

inline const std::filesystem::path& write_input(const uint8_t* data, size_t size, const std::string& extension) {
  const auto& path = input_path(extension);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace bsc::fuzz

#include "sequence.h"

#include <glob.h>

#include <algorithm>
#include <cctype>

#include "errors.h"
#include "parallel.h"

namespace bsc {

bool natural_less(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i]));
    const bool db = std::isdigit(static_cast<unsigned char>(b[j]));
    if (da && db) {
      size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      // Compare by value: strip leading zeros, then longer is larger, then digit-wise.
      size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      const size_t la = ie - is, lb = je - js;
      if (la != lb) return la < lb;
      const int c = a.compare(is, la, b, js, lb);
      if (c != 0) return c < 0;
      if ((ie - i) != (je - j)) return (ie - i) < (je - j);  // fewer leading zeros first
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

namespace {

bool has_mesh_extension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return is_supported_mesh_extension(ext);
}

}  // namespace

std::vector<std::filesystem::path> expand_sequence(const std::vector<std::string>& arguments,
                                                   bool keep_order) {
  std::vector<std::filesystem::path> files;
  for (const auto& arg : arguments) {
    std::error_code ec;
    if (std::filesystem::is_directory(arg, ec)) {
      std::vector<std::filesystem::path> in_dir;
      for (const auto& entry : std::filesystem::directory_iterator(arg, ec)) {
        if (entry.is_regular_file(ec) && has_mesh_extension(entry.path())) in_dir.push_back(entry.path());
      }
      if (ec) throw InputError(arg, "cannot list the directory: " + ec.message());
      if (in_dir.empty()) throw InputError(arg, "the directory holds no mesh files (.obj .off .ply .stl .xyz)");
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else if (arg.find_first_of("*?[") != std::string::npos) {
      glob_t matches{};
      const int rc = ::glob(arg.c_str(), 0, nullptr, &matches);
      if (rc != 0) {
        ::globfree(&matches);
        throw InputError(arg, "the pattern matches no files");
      }
      for (size_t k = 0; k < matches.gl_pathc; ++k) files.emplace_back(matches.gl_pathv[k]);
      ::globfree(&matches);
    } else {
      files.emplace_back(arg);  // existence is checked when it is read, with its own message
    }
  }
  if (!keep_order) {
    std::stable_sort(files.begin(), files.end(), [](const auto& x, const auto& y) {
      return natural_less(x.string(), y.string());
    });
  }
  return files;
}

std::vector<SequenceFrame> load_sequence(const std::vector<std::filesystem::path>& files,
                                         const LoadOptions& options, int threads) {
  std::vector<SequenceFrame> frames(files.size());
  parallel_for(static_cast<int>(files.size()), threads, [&](int i) {
    frames[i].path = files[i];
    try {
      frames[i].loaded = load_mesh(files[i], options);
    } catch (const InputError& e) {
      frames[i].error = e.what();
    }
  });
  return frames;
}

}  // namespace bsc

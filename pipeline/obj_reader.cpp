#include "obj_reader.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <string_view>
#include <vector>

#include "errors.h"

namespace bsc {
namespace {

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t pos = 0;
  while (pos < line.size()) {
    while (pos < line.size() && std::isspace(static_cast<unsigned char>(line[pos]))) ++pos;
    const std::size_t start = pos;
    while (pos < line.size() && !std::isspace(static_cast<unsigned char>(line[pos]))) ++pos;
    if (pos > start) out.push_back(line.substr(start, pos - start));
  }
  return out;
}

}  // namespace

RawMesh read_obj(const std::filesystem::path& path, long long max_vertices) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open the file for reading");
  RawMesh raw;
  const long long max_triangles = kFacesPerVertexLimit * max_vertices;
  std::string joined;  // a record continued over several lines
  int line_number = 0, record_line = 0;
  std::vector<int> corners;
  std::string buffer;
  while (std::getline(in, buffer)) {  // line by line: the text is never held whole
    std::string_view line = buffer;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (joined.empty()) record_line = line_number;
    if (!line.empty() && line.back() == '\\') {
      joined.append(line.substr(0, line.size() - 1)).push_back(' ');
      continue;
    }
    std::string_view record = line;
    if (!joined.empty()) {
      joined.append(line);
      record = joined;
    }
    auto fail = [&](const std::string& why) -> void {
      throw InputError(path.string(), "line " + std::to_string(record_line) + ": " + why);
    };
    if (const auto hash = record.find('#'); hash != std::string_view::npos)
      record = record.substr(0, hash);
    const auto w = words(record);
    if (!w.empty() && w[0] == "v") {
      if (w.size() < 4) fail("a vertex needs three coordinates");
      double xyz[3];
      for (int k = 0; k < 3; ++k) {
        const std::string token(w[k + 1]);
        char* end = nullptr;
        xyz[k] = std::strtod(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0') fail(quoted_token(token) + " is not a number");
        if (!std::isfinite(xyz[k]))
          fail("non-finite coordinate " + quoted_token(token) + " (NaN or Inf)");
      }
      if (static_cast<long long>(raw.points.size()) >= max_vertices)
        fail("more than " + std::to_string(max_vertices) +
             " vertices, the limit (see --max-vertices)");
      raw.points.emplace_back(xyz[0], xyz[1], xyz[2]);
    } else if (!w.empty() && w[0] == "f") {
      corners.clear();
      for (std::size_t k = 1; k < w.size(); ++k) {
        const std::string_view corner = w[k].substr(0, w[k].find('/'));
        long long index = 0;
        const auto [ptr, ec] = std::from_chars(corner.data(), corner.data() + corner.size(), index);
        if (corner.empty() || ec != std::errc() || ptr != corner.data() + corner.size() ||
            index < -2'000'000'000LL || index > 2'000'000'000LL)
          fail("bad face corner " + quoted_token(w[k]));
        // 1-based; negative counts back from the last vertex read so far; 0 is invalid (-1).
        const long long zero_based = index > 0   ? index - 1
                                     : index < 0 ? static_cast<long long>(raw.points.size()) + index
                                                 : -1;
        corners.push_back(static_cast<int>(std::clamp<long long>(zero_based, -1, 2'000'000'000LL)));
      }
      if (corners.size() < 3) {
        ++raw.short_faces;
      } else {
        if (corners.size() > 3) ++raw.polygons_triangulated;
        if (static_cast<long long>(raw.triangles.size() + corners.size() - 2) > max_triangles)
          fail("more than " + std::to_string(max_triangles) +
               " faces, the limit (see --max-vertices)");
        for (std::size_t k = 1; k + 1 < corners.size(); ++k)
          raw.triangles.push_back({corners[0], corners[k], corners[k + 1]});
      }
    }
    joined.clear();
  }
  return raw;
}

}  // namespace bsc

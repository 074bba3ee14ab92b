#include "off_reader.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string_view>

#include "errors.h"

namespace bsc {
namespace {

// Lines of the file without comments, each split into whitespace-separated tokens on demand.
class OffLines {
 public:
  OffLines(const std::filesystem::path& path, std::string text)
      : path_(path.string()), text_(std::move(text)) {}

  // The next line holding a token (comments and blank lines skipped); false at the end.
  bool next() {
    while (pos_ < text_.size()) {
      const auto eol = text_.find('\n', pos_);
      const std::size_t end = eol == std::string::npos ? text_.size() : eol;
      line_ = std::string_view(text_).substr(pos_, end - pos_);
      pos_ = end + 1;
      ++number_;
      if (const auto hash = line_.find('#'); hash != std::string_view::npos)
        line_ = line_.substr(0, hash);
      cursor_ = 0;
      skip_space();
      if (cursor_ < line_.size()) return true;
    }
    return false;
  }
  bool has_token() {
    skip_space();
    return cursor_ < line_.size();
  }
  std::string_view token() {
    skip_space();
    const std::size_t start = cursor_;
    while (cursor_ < line_.size() && !std::isspace(static_cast<unsigned char>(line_[cursor_])))
      ++cursor_;
    return line_.substr(start, cursor_ - start);
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(path_, "line " + std::to_string(number_) + ": " + why);
  }
  double number() {
    const std::string_view t = token();
    if (t.empty()) fail("a vertex needs three coordinates");
    double value = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
    // from_chars refuses "inf"/"nan" spelt with a sign or case it does not know; strtod
    // gives the same verdict for them.
    if (ec != std::errc() || ptr != t.data() + t.size()) {
      const std::string copy(t);
      char* end = nullptr;
      value = std::strtod(copy.c_str(), &end);
      if (end == copy.c_str() || *end != '\0') fail(quoted_token(t) + " is not a number");
    }
    if (!std::isfinite(value)) fail("non-finite coordinate " + quoted_token(t) + " (NaN or Inf)");
    return value;
  }
  long long integer(const char* what) {
    const std::string_view t = token();
    long long value = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
    if (t.empty() || ec != std::errc() || ptr != t.data() + t.size())
      fail(std::string("bad ") + what + " " + quoted_token(t));
    return value;
  }

 private:
  void skip_space() {
    while (cursor_ < line_.size() && std::isspace(static_cast<unsigned char>(line_[cursor_])))
      ++cursor_;
  }
  std::string path_;
  std::string text_;
  std::size_t pos_ = 0;
  std::string_view line_;
  std::size_t cursor_ = 0;
  int number_ = 0;
};

}  // namespace

RawMesh read_off_ascii(const std::filesystem::path& path, long long max_vertices) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open the file for reading");
  OffLines lines(path, std::string(std::istreambuf_iterator<char>(in), {}));
  if (!lines.next()) throw InputError(path.string(), "the file holds no OFF header");
  const std::string_view magic = lines.token();
  if (magic.find('4') != std::string_view::npos || magic.find('n') != std::string_view::npos)
    lines.fail("4OFF and nOFF (other dimensions than 3) are not supported");
  if (!lines.has_token() && !lines.next())
    lines.fail("the header needs vertex, face and edge counts");
  const long long vertices = lines.integer("vertex count");
  const long long faces = lines.integer("face count");
  if (vertices < 0 || faces < 0) lines.fail("negative counts in the header");
  if (vertices > max_vertices)
    lines.fail("the header declares " + std::to_string(vertices) +
               " vertices, more than the limit of " + std::to_string(max_vertices));

  RawMesh raw;
  raw.points.reserve(static_cast<std::size_t>(vertices));
  for (long long v = 0; v < vertices; ++v) {
    if (!lines.next())
      throw InputError(path.string(), "truncated: the header declares " + std::to_string(vertices) +
                                          " vertices, the file holds " + std::to_string(v));
    const double x = lines.number(), y = lines.number(), z = lines.number();
    raw.points.emplace_back(x, y, z);
  }
  const long long max_triangles = kFacesPerVertexLimit * max_vertices;
  for (long long f = 0; f < faces; ++f) {
    if (!lines.next())
      throw InputError(path.string(), "truncated: the header declares " + std::to_string(faces) +
                                          " faces, the file holds " + std::to_string(f));
    const long long corners = lines.integer("face corner count");
    if (corners < 0 || corners > 1'000'000)
      lines.fail("a face with " + std::to_string(corners) + " corners");
    std::vector<int> face(static_cast<std::size_t>(corners));
    for (auto& index : face) {
      const long long i = lines.integer("vertex index");
      if (i < -1 - 2'000'000'000LL || i > 2'000'000'000LL)
        lines.fail("vertex index " + std::to_string(i));
      index = static_cast<int>(i);
    }
    if (corners < 3) {
      ++raw.short_faces;
      continue;
    }
    if (corners > 3) ++raw.polygons_triangulated;
    if (static_cast<long long>(raw.triangles.size()) + corners - 2 > max_triangles)
      lines.fail("more than " + std::to_string(max_triangles) +
                 " faces, the limit (see --max-vertices)");
    for (std::size_t k = 1; k + 1 < face.size(); ++k)
      raw.triangles.push_back({face[0], face[k], face[k + 1]});
  }
  return raw;
}

namespace {

// Binary OFF (Geomview): after the "OFF BINARY" line, int32 vertex, face and edge counts;
// per vertex 3 floats (+3 normal with N, +4 colour with C, +2 texture with ST); per face
// an int32 corner count, the indices, an int32 colour count and that many floats.
class BinaryCursor {
 public:
  BinaryCursor(std::string_view bytes, std::size_t pos, bool big_endian)
      : bytes_(bytes), pos_(pos), big_(big_endian) {}
  bool has(std::size_t n) const { return bytes_.size() - pos_ >= n; }
  std::uint32_t word() {
    const auto* b = reinterpret_cast<const unsigned char*>(bytes_.data() + pos_);
    pos_ += 4;
    return big_ ? (std::uint32_t{b[0]} << 24 | std::uint32_t{b[1]} << 16 |
                   std::uint32_t{b[2]} << 8 | b[3])
                : (std::uint32_t{b[3]} << 24 | std::uint32_t{b[2]} << 16 |
                   std::uint32_t{b[1]} << 8 | b[0]);
  }
  std::int32_t integer() { return static_cast<std::int32_t>(word()); }
  float real() {
    const std::uint32_t w = word();
    float f;
    std::memcpy(&f, &w, 4);
    return f;
  }
  void skip(std::size_t n) { pos_ += n; }
  std::size_t remaining() const { return bytes_.size() - pos_; }

 private:
  std::string_view bytes_;
  std::size_t pos_;
  bool big_;
};

}  // namespace

RawMesh read_off_binary(const std::filesystem::path& path, long long max_vertices) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open the file for reading");
  const std::string bytes(std::istreambuf_iterator<char>(in), {});
  auto fail = [&](const std::string& why) -> void {
    throw InputError(path.string(), "binary OFF: " + why);
  };
  // The magic line, after any comment lines.
  std::size_t line = 0;
  while (line < bytes.size() &&
         (bytes[line] == '#' || bytes[line] == '\n' || bytes[line] == '\r')) {
    const auto next = bytes.find('\n', line);
    line = next == std::string::npos ? bytes.size() : next + 1;
  }
  const auto eol = bytes.find('\n', line);
  if (eol == std::string::npos) fail("no header line");
  const std::string_view header = std::string_view(bytes).substr(line, eol - line);
  const std::string_view magic = header.substr(0, header.find_first_of(" \t\r"));
  if (magic.find('4') != std::string_view::npos || magic.find('n') != std::string_view::npos)
    fail("4OFF and nOFF (other dimensions than 3) are not supported");
  const std::string_view prefix = magic.substr(0, magic.size() >= 3 ? magic.size() - 3 : 0);
  const std::size_t vertex_floats = 3 + (prefix.find('N') != std::string_view::npos ? 3 : 0) +
                                    (prefix.find('C') != std::string_view::npos ? 4 : 0) +
                                    (prefix.find("ST") != std::string_view::npos ? 2 : 0);
  // The format says big-endian; some writers use the host order: take the reading whose
  // counts the file can hold.
  const std::size_t start = eol + 1;
  if (bytes.size() < start + 12) fail("truncated header");
  bool big = true;
  for (bool candidate : {true, false}) {
    BinaryCursor c(bytes, start, candidate);
    const long long v = c.integer(), f = c.integer();
    c.integer();
    if (v >= 0 && f >= 0 &&
        static_cast<long double>(v) * vertex_floats * 4 + static_cast<long double>(f) * 8 <=
            c.remaining()) {
      big = candidate;
      break;
    }
    if (!candidate) fail("the counts do not fit the file (truncated or corrupt)");
  }
  BinaryCursor c(bytes, start, big);
  const long long vertices = c.integer(), faces = c.integer();
  c.integer();
  if (vertices > max_vertices)
    fail("the header declares " + std::to_string(vertices) + " vertices, more than the limit of " +
         std::to_string(max_vertices));
  RawMesh raw;
  raw.points.reserve(static_cast<std::size_t>(vertices));
  for (long long v = 0; v < vertices; ++v) {
    if (!c.has(4 * vertex_floats)) fail("truncated in vertex " + std::to_string(v));
    const double x = c.real(), y = c.real(), z = c.real();
    c.skip(4 * (vertex_floats - 3));
    raw.points.emplace_back(x, y, z);  // non-finite values are reported by validation
  }
  const long long max_triangles = kFacesPerVertexLimit * max_vertices;
  std::vector<int> face;
  for (long long f = 0; f < faces; ++f) {
    if (!c.has(4)) fail("truncated in face " + std::to_string(f));
    const long long corners = c.integer();
    if (corners < 0 || !c.has(4 * static_cast<std::size_t>(corners) + 4))
      fail("face " + std::to_string(f) + " declares " + std::to_string(corners) +
           " corners (truncated or corrupt)");
    face.resize(static_cast<std::size_t>(corners));
    for (auto& index : face) index = c.integer();
    const long long colours = c.integer();
    if (colours < 0 || colours > 4 || !c.has(4 * static_cast<std::size_t>(colours)))
      fail("face " + std::to_string(f) + " declares " + std::to_string(colours) + " colour values");
    c.skip(4 * static_cast<std::size_t>(colours));
    if (corners < 3) {
      ++raw.short_faces;
      continue;
    }
    if (corners > 3) ++raw.polygons_triangulated;
    if (static_cast<long long>(raw.triangles.size()) + corners - 2 > max_triangles)
      fail("more than " + std::to_string(max_triangles) + " faces, the limit (see --max-vertices)");
    for (std::size_t k = 1; k + 1 < face.size(); ++k)
      raw.triangles.push_back({face[0], face[k], face[k + 1]});
  }
  return raw;
}

}  // namespace bsc

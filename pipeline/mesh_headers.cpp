#include "mesh_headers.h"

#include <cctype>
#include <charconv>
#include <cstring>
#include <vector>

#include "errors.h"

namespace bsc {
namespace {

std::string count_text(long long n) { return std::to_string(n); }

bool parse_count(std::string_view token, long long& value) {
  if (token.empty()) return false;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && ptr == token.data() + token.size() && value >= 0;
}

// Whitespace-separated tokens with '#' comments to the end of the line (OFF).
struct Cursor {
  std::string_view text;
  std::size_t pos = 0;
  void skip_space_and_comments() {
    while (pos < text.size()) {
      const char c = text[pos];
      if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos;
      } else if (c == '#') {
        const auto eol = text.find('\n', pos);
        pos = eol == std::string_view::npos ? text.size() : eol + 1;
      } else {
        break;
      }
    }
  }
  std::string_view token() {
    skip_space_and_comments();
    const std::size_t start = pos;
    while (pos < text.size() && !std::isspace(static_cast<unsigned char>(text[pos]))) ++pos;
    return text.substr(start, pos - start);
  }
};

struct Refusal {
  std::string file;
  std::string extension;
  [[noreturn]] void operator()(const std::string& why) const {
    throw InputError(file, "not a valid ." + extension + " file: " + why);
  }
};

void check_limits(const Refusal& refuse, long long vertices, long long faces,
                  long long max_vertices) {
  if (vertices > max_vertices)
    refuse("its header declares " + count_text(vertices) + " vertices, more than the limit of " +
           count_text(max_vertices));
  if (faces > kFacesPerVertexLimit * max_vertices)
    refuse("its header declares " + count_text(faces) + " faces, more than the limit of " +
           count_text(kFacesPerVertexLimit * max_vertices));
}

// "[ST][C][N][4][n]OFF [BINARY]", then (nOFF) the dimension, then vertex, face, edge counts.
void check_off(const Refusal& refuse, std::string_view head, std::uint64_t size,
               long long max_vertices) {
  Cursor c{head};
  const std::string_view magic = c.token();
  const bool is_off =
      magic.size() >= 3 && magic.substr(magic.size() - 3) == "OFF" &&
      magic.substr(0, magic.size() - 3).find_first_not_of("STCN4n") == std::string_view::npos;
  if (!is_off) refuse("the header does not start with OFF (found " + quoted_token(magic) + ")");
  const bool has_dimension = magic.find('n') != std::string_view::npos;
  const auto eol = head.find('\n', c.pos);
  const std::string_view rest_of_line =
      head.substr(c.pos, eol == std::string_view::npos ? head.size() - c.pos : eol - c.pos);
  const bool binary = rest_of_line.find("BINARY") != std::string_view::npos;

  long long counts[3] = {0, 0, 0};
  if (binary) {
    std::size_t pos = eol == std::string_view::npos ? head.size() : eol + 1;
    const int fields = has_dimension ? 4 : 3;
    if (head.size() < pos + 4 * fields) refuse("the binary header is truncated");
    // The byte order is not named by the format: accept whichever reading fits the file.
    long long little[4], big[4];
    for (int k = 0; k < fields; ++k) {
      const auto* b = reinterpret_cast<const unsigned char*>(head.data() + pos + 4 * k);
      little[k] = static_cast<std::int32_t>(b[0] | b[1] << 8 | b[2] << 16 |
                                            static_cast<std::uint32_t>(b[3]) << 24);
      big[k] = static_cast<std::int32_t>(b[3] | b[2] << 8 | b[1] << 16 |
                                         static_cast<std::uint32_t>(b[0]) << 24);
    }
    const int first = has_dimension ? 1 : 0;
    const std::uint64_t body = size - std::min<std::uint64_t>(size, pos + 4 * fields);
    auto fits = [&](const long long* v) {
      return v[first] >= 0 && v[first + 1] >= 0 && v[first + 2] >= 0 &&
             static_cast<long double>(v[first]) * 12 + static_cast<long double>(v[first + 1]) * 4 <=
                 body;
    };
    const long long* chosen = fits(little) ? little : fits(big) ? big : nullptr;
    if (!chosen)
      refuse("its binary header declares " + count_text(little[first]) + " vertices and " +
             count_text(little[first + 1]) + " faces, more than its " + std::to_string(size) +
             " bytes can hold (truncated or corrupt)");
    for (int k = 0; k < 3; ++k) counts[k] = chosen[first + k];
  } else {
    if (has_dimension) {
      long long dimension = 0;
      if (!parse_count(c.token(), dimension)) refuse("nOFF needs a dimension after the magic");
    }
    static const char* names[3] = {"vertex", "face", "edge"};
    for (int k = 0; k < 3; ++k) {
      const std::string_view token = c.token();
      if (!parse_count(token, counts[k]))
        refuse(std::string("the header needs vertex, face and edge counts; the ") + names[k] +
               " count is " + quoted_token(token));
    }
    // Each vertex line holds at least "0 0 0" and a separator, each face line a count.
    const std::uint64_t body = size - std::min<std::uint64_t>(size, c.pos);
    if (static_cast<long double>(counts[0]) * 6 + static_cast<long double>(counts[1]) * 2 >
        body + 1)
      refuse("its header declares " + count_text(counts[0]) + " vertices and " +
             count_text(counts[1]) + " faces, more than its " + std::to_string(size) +
             " bytes can hold (truncated or corrupt)");
  }
  check_limits(refuse, counts[0], counts[1], max_vertices);
}

// Bytes of a PLY scalar type; 0 when unknown.
int ply_type_size(std::string_view type) {
  static const std::pair<const char*, int> types[] = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  for (const auto& [name, bytes] : types)
    if (type == name) return bytes;
  return 0;
}

bool ply_integer_type(std::string_view type) {
  return type != "float" && type != "float32" && type != "double" && type != "float64";
}

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t pos = 0;
  while (pos < line.size()) {
    while (pos < line.size() && std::isspace(static_cast<unsigned char>(line[pos]))) ++pos;
    const std::size_t start = pos;
    while (pos < line.size() && !std::isspace(static_cast<unsigned char>(line[pos]))) ++pos;
    if (pos > start) words.push_back(line.substr(start, pos - start));
  }
  return words;
}

void check_ply(const Refusal& refuse, std::string_view head, std::uint64_t size,
               long long max_vertices) {
  struct Element {
    std::string name;
    long long count = 0;
    int properties = 0;
    long long min_binary_bytes = 0;  // fixed scalars plus list counts
  };
  std::vector<Element> elements;
  std::string format;
  std::size_t pos = 0;
  int line_number = 0;
  bool ended = false;
  while (pos < head.size()) {
    auto eol = head.find('\n', pos);
    if (eol == std::string_view::npos) break;
    std::string_view line = head.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const auto words = split_words(line);
    if (line_number == 1) {
      if (words.size() != 1 || words[0] != "ply") refuse("the first line must be 'ply'");
      continue;
    }
    if (words.empty()) continue;
    const std::string_view key = words[0];
    const std::string where = "header line " + std::to_string(line_number) + ": ";
    // OpenMesh's PLY reader can loop on a header with control bytes: only text is let through.
    for (char ch : line)
      if (!std::isprint(static_cast<unsigned char>(ch)) && ch != '\t')
        refuse(where + "a header line holds a byte that is not text");
    if (key == "end_header") {
      ended = true;
      break;
    }
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (words.size() < 2 || (words[1] != "ascii" && words[1] != "binary_little_endian" &&
                               words[1] != "binary_big_endian"))
        refuse(where + "unknown format " + quoted_token(words.size() > 1 ? words[1] : ""));
      if (words.size() != 3 || words[2] != "1.0") refuse(where + "the format version must be 1.0");
      if (!format.empty()) refuse(where + "a second format line");
      format = std::string(words[1]);
    } else if (key == "element") {
      Element e;
      if (words.size() != 3 || !parse_count(words[2], e.count))
        refuse(where + "expected 'element NAME COUNT'");
      e.name = std::string(words[1]);
      // The counts checked below must be the ones the reader uses: one element per name.
      for (const auto& other : elements)
        if (other.name == e.name)
          refuse(where + "element " + quoted_token(e.name) + " declared twice");
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) refuse(where + "a property before any element");
      Element& e = elements.back();
      if (words.size() == 5 && words[1] == "list") {
        const int count_bytes = ply_type_size(words[2]);
        if (count_bytes == 0 || !ply_integer_type(words[2]) || ply_type_size(words[3]) == 0)
          refuse(where + "bad list property types");
        e.min_binary_bytes += count_bytes;
      } else if (words.size() == 3) {
        const int bytes = ply_type_size(words[1]);
        if (bytes == 0) refuse(where + "unknown property type " + quoted_token(words[1]));
        e.min_binary_bytes += bytes;
      } else {
        refuse(where + "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
      }
      ++e.properties;
    } else {
      refuse(where + "unknown keyword " + quoted_token(key));
    }
  }
  if (!ended) {
    if (head.size() >= kMeshHeaderBytes) refuse("the header is longer than 64 KiB");
    refuse("the header has no end_header line (truncated)");
  }
  if (format.empty()) refuse("the header has no format line");
  // An element without properties takes no bytes, so no file size bounds its count; the
  // reader would still step through every one of them.
  for (const auto& e : elements)
    if (e.count > 0 && e.properties == 0)
      refuse("its header declares " + count_text(e.count) + " " + e.name +
             " elements without properties");
  const std::uint64_t body = size - std::min<std::uint64_t>(size, pos);
  long double needed = 0;
  for (const auto& e : elements) {
    // ASCII: every value takes at least one character and a separator.
    needed += static_cast<long double>(e.count) *
              (format == "ascii" ? 2 * e.properties : e.min_binary_bytes);
  }
  if (format == "ascii" && needed > 0) needed -= 1;  // the last value needs no separator
  if (needed > body) {
    std::string declared;
    for (const auto& e : elements)
      declared += (declared.empty() ? "" : ", ") + count_text(e.count) + " " + e.name;
    refuse("truncated or corrupt: its header declares " + declared + ", more than its " +
           std::to_string(body) + " bytes of data can hold");
  }
  long long vertices = 0, faces = 0;
  for (const auto& e : elements) {
    if (e.name == "vertex") vertices = e.count;
    if (e.name == "face") faces = e.count;
  }
  check_limits(refuse, vertices, faces, max_vertices);
}

// Binary STL when the size is exactly 84 + 50 x (the count at byte 80); otherwise ASCII,
// which starts with "solid" (OpenMesh decides the same way).
void check_stl(const Refusal& refuse, std::string_view head, std::uint64_t size,
               long long max_vertices) {
  long long triangles = -1;
  if (size >= 84 && head.size() >= 84) {
    const auto* b = reinterpret_cast<const unsigned char*>(head.data() + 80);
    triangles = static_cast<long long>(b[0] | b[1] << 8 | b[2] << 16 |
                                       static_cast<std::uint32_t>(b[3]) << 24);
    if (84 + 50 * static_cast<std::uint64_t>(triangles) == size) {
      if (triangles > kFacesPerVertexLimit * max_vertices)
        refuse("its header declares " + count_text(triangles) +
               " triangles, more than the limit of " +
               count_text(kFacesPerVertexLimit * max_vertices));
      return;
    }
  }
  std::size_t start = 0;
  while (start < head.size() && std::isspace(static_cast<unsigned char>(head[start]))) ++start;
  std::string first(head.substr(start, 5));
  for (char& ch : first) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (first == "solid") return;
  if (triangles < 0)
    refuse("too short for a binary STL (" + std::to_string(size) +
           " bytes) and not an ASCII one (no 'solid')");
  refuse("not ASCII (no 'solid') and not binary: its header declares " + count_text(triangles) +
         " triangles, which take " +
         std::to_string(84 + 50 * static_cast<std::uint64_t>(triangles)) +
         " bytes, but the file has " + std::to_string(size) + " (truncated or corrupt)");
}

}  // namespace

void check_mesh_header(const std::string& file, const std::string& extension, std::string_view head,
                       std::uint64_t file_size, long long max_vertices) {
  const Refusal refuse{file, extension};
  if (extension == "off") check_off(refuse, head, file_size, max_vertices);
  if (extension == "ply") check_ply(refuse, head, file_size, max_vertices);
  if (extension == "stl") check_stl(refuse, head, file_size, max_vertices);
}

}  // namespace bsc

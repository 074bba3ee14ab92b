#include "mesh_io.h"

#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/IO/reader/PLYReader.hh>
#include <OpenMesh/Core/IO/reader/STLReader.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <mutex>
#include <sstream>
#include <string_view>

#include "atomic_file.h"
#include "errors.h"
#include "mesh_headers.h"
#include "obj_reader.h"
#include "off_reader.h"

namespace bsc {
namespace {

namespace OM = OpenMesh;
namespace OMIO = OpenMesh::IO;

// Collects what an OpenMesh reader produces into RawMesh, without OpenMesh's halfedge
// structure: that structure silently drops or duplicates non-manifold faces, and those
// are exactly what validation must see.
class RawImporter final : public OMIO::BaseImporter {
 public:
  RawImporter(RawMesh& raw, long long max_vertices)
      : raw_(raw),
        max_vertices_(max_vertices),
        max_triangles_(kFacesPerVertexLimit * max_vertices) {}

  // Set when the file holds more vertices or faces than the limit: the rest of the file is
  // then read without being stored (OpenMesh's readers cannot be stopped from outside).
  bool over_limit() const { return over_limit_; }

  OM::VertexHandle add_vertex(const OM::Vec3f& p) override {
    return add_vertex(OM::Vec3d(p[0], p[1], p[2]));
  }
  OM::VertexHandle add_vertex(const OM::Vec3d& p) override {
    if (static_cast<long long>(raw_.points.size()) >= max_vertices_) {
      over_limit_ = true;
      return OM::VertexHandle();
    }
    raw_.points.emplace_back(p[0], p[1], p[2]);
    return OM::VertexHandle(static_cast<int>(raw_.points.size()) - 1);
  }
  OM::VertexHandle add_vertex() override { return add_vertex(OM::Vec3d(0, 0, 0)); }
  OM::HalfedgeHandle add_edge(OM::VertexHandle, OM::VertexHandle) override {
    return OM::HalfedgeHandle();
  }
  OM::FaceHandle add_face(const VHandles& corners) override {
    if (corners.size() < 3) {
      ++raw_.short_faces;
      return OM::FaceHandle();
    }
    if (over_limit_ ||
        static_cast<long long>(raw_.triangles.size() + corners.size()) > max_triangles_) {
      over_limit_ = true;
      return OM::FaceHandle();
    }
    if (corners.size() > 3) ++raw_.polygons_triangulated;
    for (size_t k = 1; k + 1 < corners.size(); ++k) {
      raw_.triangles.push_back({corners[0].idx(), corners[k].idx(), corners[k + 1].idx()});
    }
    return OM::FaceHandle(static_cast<int>(raw_.triangles.size()) - 1);
  }
  OM::FaceHandle add_face(OM::HalfedgeHandle) override { return OM::FaceHandle(); }
  void set_point(OM::VertexHandle vh, const OM::Vec3f& p) override {
    if (vh.idx() >= 0 && static_cast<size_t>(vh.idx()) < raw_.points.size())
      raw_.points[vh.idx()] = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  size_t n_vertices() const override { return raw_.points.size(); }
  size_t n_faces() const override { return raw_.triangles.size(); }
  size_t n_edges() const override { return 0; }

  // Attributes the pipeline does not use.
  void add_face_texcoords(OM::FaceHandle, OM::VertexHandle,
                          const std::vector<OM::Vec2f>&) override {}
  void add_face_texcoords(OM::FaceHandle, OM::VertexHandle,
                          const std::vector<OM::Vec3f>&) override {}
  void set_face_texindex(OM::FaceHandle, int) override {}
  void set_halfedge(OM::VertexHandle, OM::HalfedgeHandle) override {}
  void set_normal(OM::VertexHandle, const OM::Vec3f&) override {}
  void set_normal(OM::VertexHandle, const OM::Vec3d&) override {}
  void set_color(OM::VertexHandle, const OM::Vec3uc&) override {}
  void set_color(OM::VertexHandle, const OM::Vec4uc&) override {}
  void set_color(OM::VertexHandle, const OM::Vec3f&) override {}
  void set_color(OM::VertexHandle, const OM::Vec4f&) override {}
  void set_texcoord(OM::VertexHandle, const OM::Vec2f&) override {}
  void set_status(OM::VertexHandle, const OM::Attributes::StatusInfo&) override {}
  void set_next(OM::HalfedgeHandle, OM::HalfedgeHandle) override {}
  void set_face(OM::HalfedgeHandle, OM::FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(OM::HalfedgeHandle, const OM::Vec2f&) override {}
  void set_texcoord(OM::VertexHandle, const OM::Vec3f&) override {}
  void set_texcoord(OM::HalfedgeHandle, const OM::Vec3f&) override {}
  void set_status(OM::HalfedgeHandle, const OM::Attributes::StatusInfo&) override {}
  void set_color(OM::EdgeHandle, const OM::Vec3uc&) override {}
  void set_color(OM::EdgeHandle, const OM::Vec4uc&) override {}
  void set_color(OM::EdgeHandle, const OM::Vec3f&) override {}
  void set_color(OM::EdgeHandle, const OM::Vec4f&) override {}
  void set_status(OM::EdgeHandle, const OM::Attributes::StatusInfo&) override {}
  void set_normal(OM::FaceHandle, const OM::Vec3f&) override {}
  void set_normal(OM::FaceHandle, const OM::Vec3d&) override {}
  void set_color(OM::FaceHandle, const OM::Vec3uc&) override {}
  void set_color(OM::FaceHandle, const OM::Vec4uc&) override {}
  void set_color(OM::FaceHandle, const OM::Vec3f&) override {}
  void set_color(OM::FaceHandle, const OM::Vec4f&) override {}
  void set_status(OM::FaceHandle, const OM::Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}

 private:
  RawMesh& raw_;
  long long max_vertices_;
  long long max_triangles_;
  bool over_limit_ = false;
};

// OpenMesh's reader objects keep per-file state in members, so one instance must not
// parse two files at once. Each set below is used by one thread at a time; sets are
// created on demand and never destroyed (each constructor registers the reader with
// OpenMesh's IOManager, which keeps the pointer).
struct ReaderSet {
  OMIO::_PLYReader_ ply;
  OMIO::_STLReader_ stl;
  OMIO::BaseReader* for_extension(const std::string& ext) {
    if (ext == "ply") return &ply;
    if (ext == "stl" || ext == "stla" || ext == "stlb") return &stl;
    return nullptr;
  }
};

class ReaderPool {
 public:
  ReaderSet* acquire() {
    std::lock_guard lock(mutex_);
    if (free_.empty()) {
      ::omerr().disable();  // readers print to omerr; problems are reported as findings
      ::omlog().disable();
      ::omout().disable();
      free_.push_back(new ReaderSet());  // registers with IOManager: under our lock
    }
    ReaderSet* set = free_.back();
    free_.pop_back();
    return set;
  }
  void release(ReaderSet* set) {
    std::lock_guard lock(mutex_);
    free_.push_back(set);
  }

 private:
  std::mutex mutex_;
  std::vector<ReaderSet*> free_;
};

ReaderPool& reader_pool() {
  static ReaderPool* pool = new ReaderPool();  // never destroyed: readers outlive main
  return *pool;
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string over_limit_message(long long max_vertices) {
  return "holds more than " + std::to_string(max_vertices) + " vertices or " +
         std::to_string(kFacesPerVertexLimit * max_vertices) +
         " faces, the limit (see --max-vertices)";
}

std::string first_record_line(const std::string& text) {
  std::size_t pos = 0;
  while (pos < text.size()) {
    const auto eol = std::min(text.find('\n', pos), text.size());
    const auto start = text.find_first_not_of(" \t\r", pos);
    if (start < eol && text[start] != '#') return text.substr(start, eol - start);
    pos = eol + 1;
  }
  return {};
}

// OBJ declares no counts: its vertex ("v ") and face ("f ") records are counted by a fast
// scan (about 1 GB/s) so that a file above the limit is refused before OpenMesh parses it.
void check_obj_counts(const std::filesystem::path& path, long long max_vertices) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> buffer(1 << 20);
  long long vertices = 0, faces = 0;
  char previous = '\n', record = 0;  // record: the first character of the current line
  bool at_second = false;            // the next character decides "v " / "f "
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const std::streamsize got = in.gcount();
    for (std::streamsize i = 0; i < got; ++i) {
      const char c = buffer[i];
      if (at_second) {
        at_second = false;
        if (c == ' ' || c == '\t') {
          if (record == 'v')
            ++vertices;
          else
            ++faces;
        }
      }
      if (previous == '\n' && (c == 'v' || c == 'f')) {
        record = c;
        at_second = true;
      }
      previous = c;
    }
  }
  if (vertices > max_vertices || faces > kFacesPerVertexLimit * max_vertices)
    throw InputError(path.string(), "holds " + std::to_string(vertices) + " vertices and " +
                                        std::to_string(faces) + " faces, more than the limit of " +
                                        std::to_string(max_vertices) +
                                        " vertices (see --max-vertices)");
}

// One point per line: "x y z" (further columns, e.g. normals, ignored); '#' comments.
RawMesh read_xyz(const std::filesystem::path& path, long long max_vertices) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "cannot open the file for reading");
  RawMesh raw;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    std::string token;
    double xyz[3];
    for (double& value : xyz) {
      if (!(fields >> token)) {
        throw InputError(path.string(),
                         "line " + std::to_string(line_number) + ": expected three coordinates");
      }
      char* end = nullptr;
      value = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0') {
        throw InputError(path.string(), "line " + std::to_string(line_number) + ": " +
                                            quoted_token(token) + " is not a number");
      }
    }
    if (static_cast<long long>(raw.points.size()) >= max_vertices)
      throw InputError(path.string(), over_limit_message(max_vertices));
    raw.points.emplace_back(xyz[0], xyz[1], xyz[2]);
  }
  return raw;
}

// OpenMesh's STL reader skips a vertex whose coordinates do not parse ("nan", "1,5",
// "inf"), which later shows up as a missing face. When a read looks wrong, scan the
// vertex records ourselves to name the line and the token. Returns an empty string when
// every vertex record holds three finite numbers.
std::string diagnose_vertex_records(const std::filesystem::path& path, const std::string& ext) {
  std::ifstream in(path);
  std::string line;
  int line_number = 0;
  auto check_numbers = [&](std::istringstream& fields) -> std::string {
    for (int k = 0; k < 3; ++k) {
      std::string token;
      if (!(fields >> token))
        return "line " + std::to_string(line_number) + ": a vertex needs three coordinates";
      char* end = nullptr;
      const double value = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0')
        return "line " + std::to_string(line_number) + ": " + quoted_token(token) +
               " is not a number";
      if (!std::isfinite(value))
        return "line " + std::to_string(line_number) + ": non-finite coordinate " +
               quoted_token(token) + " (NaN or Inf)";
    }
    return {};
  };
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream fields(line);
    std::string head;
    if (!(fields >> head) || head[0] == '#') continue;
    if (ext == "stl") {
      if (head != "vertex") continue;
      if (auto problem = check_numbers(fields); !problem.empty()) return problem;
    }
  }
  return {};
}

}  // namespace

const std::vector<std::string>& supported_mesh_extensions() {
  static const std::vector<std::string> extensions = {"obj", "off", "ply", "stl", "xyz"};
  return extensions;
}

bool is_supported_mesh_extension(const std::string& extension) {
  const auto& all = supported_mesh_extensions();
  return std::find(all.begin(), all.end(), extension) != all.end();
}

// OpenMesh's ASCII PLY reader keeps reading from a failed stream when a number does not
// parse (an integer beyond int range, a stray word), and then takes garbage list counts
// and allocates without bound (found by fuzzing). Every token of the body must be a
// number, integers within int range, before it gets the file.
static void check_ply_ascii_body(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.find("format ascii") == std::string::npos) return;
  const auto end = text.find("end_header");
  if (end == std::string::npos) return;  // the header check has refused it already
  // The elements' layouts, for the list counts below: per element its record count and
  // per property whether it is a list.
  struct Element {
    long long count = 0;
    std::vector<bool> lists;
  };
  std::vector<Element> elements;
  {
    std::istringstream header(text.substr(0, end));
    std::string line;
    while (std::getline(header, line)) {
      std::istringstream words(line);
      std::string word;
      words >> word;
      if (word == "element") {
        std::string name;
        Element e;
        words >> name >> e.count;
        elements.push_back(e);
      } else if (word == "property" && !elements.empty()) {
        std::string kind;
        words >> kind;
        elements.back().lists.push_back(kind == "list");
      }
    }
  }
  // The body's tokens, one after the other (views into `text`; empty at the end).
  const char* const body = text.data() + end + 10;
  const char* const last = text.data() + text.size();
  auto next_token = [last](const char*& p) {
    while (p < last && std::isspace(static_cast<unsigned char>(*p))) ++p;
    const char* start = p;
    while (p < last && !std::isspace(static_cast<unsigned char>(*p))) ++p;
    return std::string_view(start, static_cast<size_t>(p - start));
  };
  long long total = 0;
  for (const char* p = body;;) {
    const std::string_view view = next_token(p);
    if (view.empty()) break;
    ++total;
    const std::string token(view);
    char* parsed = nullptr;
    errno = 0;
    const bool integer = token.find_first_not_of("+-0123456789") == std::string::npos;
    if (integer) {
      const long long value = std::strtoll(token.c_str(), &parsed, 10);
      if (errno == ERANGE || parsed != token.c_str() + token.size() || std::llabs(value) > INT_MAX)
        throw InputError(path.string(), "not a valid .ply file: the integer '" +
                                            token.substr(0, 24) + "' is out of range");
    } else {
      std::strtod(token.c_str(), &parsed);
      if (parsed != token.c_str() + token.size())
        throw InputError(path.string(),
                         "not a valid .ply file: '" + token.substr(0, 24) + "' is not a number");
    }
  }
  // Every list's count must be a count of the values that follow: OpenMesh's reader trusts
  // it (a count of -1 made it grow one face's index list until memory ran out). A second
  // walk over the tokens, which are all numbers by now.
  long long used = 0;
  const char* p = body;
  for (const Element& e : elements)
    for (long long r = 0; r < e.count && used < total; ++r)
      for (bool list : e.lists) {
        if (used >= total) break;
        const std::string token(next_token(p));
        ++used;
        if (!list) continue;
        char* parsed = nullptr;
        const long long n = std::strtoll(token.c_str(), &parsed, 10);
        if (parsed != token.c_str() + token.size() || n < 0 || n > total - used)
          throw InputError(path.string(), "not a valid .ply file: the list length '" +
                                              token.substr(0, 24) +
                                              "' is not a count of the values that follow");
        for (long long k = 0; k < n; ++k) next_token(p);
        used += n;
      }
}

RawMesh read_raw_mesh(const std::filesystem::path& path, long long max_vertices) {
  max_vertices = std::clamp<long long>(max_vertices, 1, kMaxFileVertices);
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError(path.string(), "no such file");
  if (std::filesystem::is_directory(status))
    throw InputError(path.string(), "is a directory, not a mesh file");
  if (!std::filesystem::is_regular_file(status))
    throw InputError(path.string(), "is not a regular file");
  const std::string ext = lower_extension(path);
  std::string first_line;  // the first line that is not a comment (OFF: the magic)
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InputError(path.string(), "cannot open the file for reading");
    std::string head(kMeshHeaderBytes, '\0');
    probe.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(probe.gcount()));
    if (head.empty()) {
      if (probe.bad()) throw InputError(path.string(), "cannot read the file");
      throw InputError(path.string(), "the file is empty");
    }
    if (!is_supported_mesh_extension(ext)) {
      throw InputError(path.string(),
                       "unknown mesh format '." + ext + "' (supported: .obj .off .ply .stl .xyz)");
    }
    check_mesh_header(path.string(), ext, head, std::filesystem::file_size(path, ec), max_vertices);
    first_line = first_record_line(head);
  }
  if (ext == "xyz") return read_xyz(path, max_vertices);
  if (ext == "obj") check_obj_counts(path, max_vertices);
  if (ext == "ply") check_ply_ascii_body(path);
  if (ext == "off" || ext == "obj") {
    RawMesh raw = ext == "obj" ? read_obj(path, max_vertices)
                  : first_line.find("BINARY") == std::string::npos
                      ? read_off_ascii(path, max_vertices)
                      : read_off_binary(path, max_vertices);
    if (raw.points.empty())
      throw InputError(path.string(), "no vertices could be read: not a valid ." + ext +
                                          " file, or an empty mesh");
    return raw;
  }

  RawMesh raw;
  RawImporter importer(raw, max_vertices);
  OMIO::Options options;
  ReaderSet* readers = reader_pool().acquire();
  bool ok = false;
  try {
    ok = readers->for_extension(ext)->read(path.string(), importer, options);
  } catch (const std::exception& e) {
    reader_pool().release(readers);
    throw InputError(path.string(), std::string("cannot parse the file: ") + e.what());
  }
  reader_pool().release(readers);
  if (importer.over_limit()) throw InputError(path.string(), over_limit_message(max_vertices));
  const bool bad_index =
      std::any_of(raw.triangles.begin(), raw.triangles.end(), [&](const auto& t) {
        return std::any_of(t.begin(), t.end(), [&](int v) {
          return v < 0 || v >= static_cast<int>(raw.points.size());
        });
      });
  if ((!ok || raw.points.empty() || raw.triangles.empty() || bad_index) && ext == "stl") {
    if (auto problem = diagnose_vertex_records(path, ext); !problem.empty())
      throw InputError(path.string(), problem);
  }
  if (!ok) throw InputError(path.string(), "cannot parse the file as ." + ext);
  if (raw.points.empty())
    throw InputError(path.string(),
                     "no vertices could be read: not a valid ." + ext + " file, or an empty mesh");
  return raw;
}

void write_obj(const std::filesystem::path& path, const Mesh& mesh) {
  write_file_atomically(path, [&](std::ostream& out) {
    out.precision(9);
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
      out << "v " << mesh.V(v, 0) << ' ' << mesh.V(v, 1) << ' ' << mesh.V(v, 2) << '\n';
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
      out << "f " << mesh.F(f, 0) + 1 << ' ' << mesh.F(f, 1) + 1 << ' ' << mesh.F(f, 2) + 1 << '\n';
  });
}

}  // namespace bsc

#include "sim/obj_loader.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <vector>

#include "sim/polygon.hpp"

namespace afrlio::sim {
namespace {

struct Counts {
  long v = 0, vt = 0, vn = 0;
};

class LineParser {
 public:
  LineParser(std::string_view line, const std::string& name, long line_no)
      : rest_(line), name_(name), line_no_(line_no) {}

  // The next whitespace-separated token, empty at the end of the line.
  std::string_view token() {
    const auto start = rest_.find_first_not_of(" \t\r");
    if (start == std::string_view::npos) {
      rest_ = {};
      return {};
    }
    rest_.remove_prefix(start);
    const auto end = rest_.find_first_of(" \t\r");
    const auto tok = rest_.substr(0, end);
    rest_.remove_prefix(end == std::string_view::npos ? rest_.size() : end);
    return tok;
  }

  double number(std::string_view what) {
    const auto tok = token();
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), value);
    if (tok.empty() || ec != std::errc() || ptr != tok.data() + tok.size() || !std::isfinite(value))
      fail("expected a finite number for " + std::string(what) + ", got \"" + std::string(tok) +
           "\"");
    return value;
  }

  [[noreturn]] void fail(const std::string& message) const {
    throw std::invalid_argument(name_ + ":" + std::to_string(line_no_) + ": " + message);
  }

 private:
  std::string_view rest_;
  const std::string& name_;
  long line_no_;
};

// Resolves one OBJ index (1-based, or negative: relative to the elements read so far) to 0-based.
long resolve_index(std::string_view tok, long count, const char* kind, const LineParser& p) {
  long idx = 0;
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), idx);
  if (tok.empty() || ec != std::errc() || ptr != tok.data() + tok.size() || idx == 0)
    p.fail(std::string("malformed ") + kind + " index \"" + std::string(tok) + "\"");
  const long resolved = idx > 0 ? idx - 1 : count + idx;
  if (resolved < 0 || resolved >= count)
    p.fail(std::string(kind) + " index " + std::to_string(idx) + " is out of range (" +
           std::to_string(count) + " defined so far)");
  return resolved;
}

// One face corner "v", "v/vt", "v//vn" or "v/vt/vn": returns the 0-based vertex index after
// checking the texture and normal references too.
int face_vertex(std::string_view corner, const Counts& counts, const LineParser& p) {
  const auto s1 = corner.find('/');
  const long v = resolve_index(corner.substr(0, s1), counts.v, "vertex", p);
  if (s1 != std::string_view::npos) {
    const auto rest = corner.substr(s1 + 1);
    const auto s2 = rest.find('/');
    const auto vt = rest.substr(0, s2);
    if (!vt.empty()) resolve_index(vt, counts.vt, "texture coordinate", p);
    if (s2 != std::string_view::npos) {
      const auto vn = rest.substr(s2 + 1);
      if (vn.empty() || vn.find('/') != std::string_view::npos)
        p.fail("malformed face corner \"" + std::string(corner) + "\"");
      resolve_index(vn, counts.vn, "normal", p);
    } else if (vt.empty()) {
      p.fail("malformed face corner \"" + std::string(corner) + "\"");
    }
  }
  return static_cast<int>(v);
}

}  // namespace

TriangleMesh parse_obj(std::istream& in, const std::string& name) {
  TriangleMesh mesh;
  Counts counts;
  std::string line, joined;
  long line_no = 0;
  std::vector<int> face;
  std::vector<Eigen::Vector3d> polygon;
  std::vector<std::array<int, 3>> local;
  while (std::getline(in, line)) {
    ++line_no;
    const long first_line = line_no;
    joined = line;
    // A trailing backslash continues the statement on the next line.
    while (!joined.empty() && (joined.back() == '\\' || joined.back() == '\r')) {
      if (joined.back() == '\r') {
        joined.pop_back();
        continue;
      }
      joined.pop_back();
      if (!std::getline(in, line)) break;
      ++line_no;
      joined += ' ';
      joined += line;
    }
    const auto hash = joined.find('#');
    LineParser p(std::string_view(joined).substr(0, hash), name, first_line);
    const auto keyword = p.token();
    if (keyword.empty()) continue;
    if (keyword == "v") {
      Eigen::Vector3d v;
      v.x() = p.number("x");
      v.y() = p.number("y");
      v.z() = p.number("z");
      const auto w_tok = p.token();
      if (!w_tok.empty()) {
        double w = 0.0;
        const auto [ptr, ec] = std::from_chars(w_tok.data(), w_tok.data() + w_tok.size(), w);
        if (ec != std::errc() || ptr != w_tok.data() + w_tok.size() || !(std::abs(w) > 0.0) ||
            !std::isfinite(w))
          p.fail("malformed vertex weight \"" + std::string(w_tok) + "\"");
        v /= w;
      }
      mesh.vertices.push_back(v);
      ++counts.v;
    } else if (keyword == "vt") {
      p.number("u");
      ++counts.vt;
    } else if (keyword == "vn") {
      p.number("x");
      p.number("y");
      p.number("z");
      ++counts.vn;
    } else if (keyword == "f" || keyword == "fo") {
      face.clear();
      for (auto tok = p.token(); !tok.empty(); tok = p.token())
        face.push_back(face_vertex(tok, counts, p));
      if (face.size() < 3)
        p.fail("a face needs at least 3 vertices, got " + std::to_string(face.size()));
      polygon.clear();
      for (const int i : face) polygon.push_back(mesh.vertices[i]);
      local.clear();
      if (!(triangulate_polygon(polygon, local) > 0.0)) p.fail("degenerate face (zero area)");
      for (const auto& t : local) mesh.triangles.push_back({face[t[0]], face[t[1]], face[t[2]]});
    }
    // Every other statement (o, g, s, usemtl, mtllib, l, p, vp, free-form) is ignored.
  }
  if (in.bad()) throw std::invalid_argument(name + ": read error");
  if (mesh.triangles.empty())
    throw std::invalid_argument(name + ": the mesh has no faces (" + std::to_string(counts.v) +
                                " vertices)");
  return mesh;
}

TriangleMesh load_obj(const std::filesystem::path& file) {
  std::error_code ec;
  std::ifstream in;
  if (std::filesystem::is_regular_file(file, ec)) in.open(file);
  if (!in.is_open()) throw std::invalid_argument(file.string() + ": cannot read the OBJ file");
  return parse_obj(in, file.string());
}

}  // namespace afrlio::sim

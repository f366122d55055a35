// Double-precision readers for the two text formats, OBJ and OFF. assimp reads them too, but
// stores float32 positions; these keep the file's digits.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "io/import_mesh_internal.h"
#include "io/parse_number.h"
#include "pattern/error.h"

namespace pattern::detail {

void add_polygon(RawMesh& raw, const std::vector<int>& corners, int label) {
  ++raw.polygons;
  if (corners.size() < 3) {
    ++raw.dropped_primitives;
    return;
  }
  if (corners.size() > 3) ++raw.triangulated_polygons;
  for (size_t k = 1; k + 1 < corners.size(); ++k) {
    raw.triangles.push_back({corners[0], corners[k], corners[k + 1]});
    raw.triangle_label.push_back(label);
  }
}

namespace {

// Splits text into lines, tracking the line number; handles \n, \r\n and \r.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find_first_of("\r\n", pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    pos_ = end;
    if (pos_ < text_.size() && text_[pos_] == '\r') ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '\n') ++pos_;
    ++line_number_;
    return true;
  }
  int line_number() const { return line_number_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int line_number_ = 0;
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\f' || c == '\v'; }

// Next whitespace-separated token of `line` from `pos`; empty at the end.
std::string_view next_token(std::string_view line, size_t& pos) {
  while (pos < line.size() && is_space(line[pos])) ++pos;
  const size_t start = pos;
  while (pos < line.size() && !is_space(line[pos])) ++pos;
  return line.substr(start, pos - start);
}

std::string at_line(const std::string& what, int line) { return what + ", line " + std::to_string(line); }

std::string quoted(std::string_view token) {
  std::string s(token.substr(0, 40));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return "'" + s + (token.size() > 40 ? "...'" : "'");
}

// Text formats must not contain NUL bytes: a binary file with the wrong extension.
void require_text(std::string_view text, const std::string& what, std::string_view format) {
  const size_t probe = std::min<size_t>(text.size(), 1 << 16);
  if (text.substr(0, probe).find('\0') != std::string_view::npos)
    throw Error(ErrorCode::bad_mesh,
                what + ": holds binary data, so it is not a text " + std::string(format) + " file",
                "check the file's extension: it must match its real format (for example .stl for binary STL)");
}

}  // namespace

RawMesh read_obj(std::string_view text, const std::string& what) {
  require_text(text, what, "OBJ");
  RawMesh raw;
  raw.reader = "obj (double)";
  std::map<std::string, int> name_index;
  std::map<std::vector<int>, int> label_index;
  std::vector<int> group_names;  // current `g` names
  int object_name = -1;          // current `o` name
  int label = -1;
  auto name_id = [&](std::string_view name) {
    auto [it, inserted] = name_index.emplace(std::string(name), static_cast<int>(raw.names.size()));
    if (inserted) raw.names.emplace_back(name);
    return it->second;
  };
  auto current_label = [&] {
    if (label >= 0) return label;
    std::vector<int> set = group_names;
    if (object_name >= 0) set.push_back(object_name);
    std::sort(set.begin(), set.end());
    set.erase(std::unique(set.begin(), set.end()), set.end());
    auto [it, inserted] = label_index.emplace(set, static_cast<int>(raw.labels.size()));
    if (inserted) raw.labels.push_back(set);
    return label = it->second;
  };

  LineReader lines(text);
  std::string_view line;
  std::vector<int> corners;
  while (lines.next(line)) {
    size_t pos = 0;
    const std::string_view key = next_token(line, pos);
    if (key.empty() || key.front() == '#') continue;
    if (key == "v") {
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        const std::string_view token = next_token(line, pos);
        if (!parse_number(token, p[k]))
          throw Error(ErrorCode::bad_mesh,
                      at_line(what, lines.line_number()) + ": vertex " + std::to_string(raw.positions.size() + 1) +
                          " has " + (token.empty() ? std::string("fewer than 3 coordinates") : "coordinate " + quoted(token) + ", not a number"),
                      "a vertex line is 'v x y z'; the file may be truncated or corrupt");
        if (!std::isfinite(p[k]))
          throw Error(ErrorCode::bad_mesh,
                      at_line(what, lines.line_number()) + ": vertex " + std::to_string(raw.positions.size() + 1) +
                          " has a non-finite coordinate " + quoted(token),
                      "fix or remove the vertex in the program that wrote the file");
      }
      raw.positions.push_back(p);
    } else if (key == "f") {
      corners.clear();
      for (std::string_view token = next_token(line, pos); !token.empty(); token = next_token(line, pos)) {
        const std::string_view index_text = token.substr(0, token.find('/'));
        long index = 0;
        if (!parse_number(index_text, index) || index == 0)
          throw Error(ErrorCode::bad_mesh,
                      at_line(what, lines.line_number()) + ": face corner " + quoted(token) + " is not a vertex index",
                      "a face line is 'f i j k ...' with 1-based (or negative, relative) vertex indices");
        const long count = static_cast<long>(raw.positions.size());
        const long resolved = index > 0 ? index - 1 : count + index;
        if (resolved < 0 || resolved >= count)
          throw Error(ErrorCode::bad_mesh,
                      at_line(what, lines.line_number()) + ": face corner " + quoted(token) + " refers to vertex " +
                          std::to_string(index) + ", but only " + std::to_string(count) +
                          " vertices are defined before this line",
                      "the file is truncated or its indices are corrupt; re-export it");
        corners.push_back(static_cast<int>(resolved));
      }
      add_polygon(raw, corners, current_label());
    } else if (key == "l" || key == "p") {
      ++raw.polygons;
      ++raw.dropped_primitives;
    } else if (key == "g") {
      group_names.clear();
      for (std::string_view token = next_token(line, pos); !token.empty(); token = next_token(line, pos))
        group_names.push_back(name_id(token));
      label = -1;
    } else if (key == "o") {
      const std::string_view rest = line.substr(std::min(pos, line.size()));
      const size_t first = rest.find_first_not_of(" \t");
      const size_t last = rest.find_last_not_of(" \t");
      object_name = first == std::string_view::npos ? -1 : name_id(rest.substr(first, last - first + 1));
      label = -1;
    }
    // vt, vn, vp, s, usemtl, mtllib, ...: attributes we do not use.
  }
  return raw;
}

RawMesh read_off(std::string_view text, const std::string& what) {
  require_text(text, what, "OFF");
  RawMesh raw;
  raw.reader = "off (double)";
  LineReader lines(text);
  std::string_view line;
  // The next non-empty, non-comment line with its comment removed.
  auto content_line = [&](std::string_view& out) {
    while (lines.next(line)) {
      const size_t hash = line.find('#');
      std::string_view body = line.substr(0, hash);
      size_t pos = 0;
      if (!next_token(body, pos).empty()) {
        out = body;
        return true;
      }
    }
    return false;
  };
  std::string_view body;
  if (!content_line(body))
    throw Error(ErrorCode::bad_mesh, what + ": the file is empty", "export the mesh again; the file holds no data");
  size_t pos = 0;
  std::string_view header = next_token(body, pos);
  if (header.size() < 3 || header.substr(header.size() - 3) != "OFF")
    throw Error(ErrorCode::bad_mesh, at_line(what, lines.line_number()) + ": starts with " + quoted(header) + ", not 'OFF'",
                "check the file's extension: it must match its real format");
  if (header != "OFF" && header != "COFF" && header != "NOFF" && header != "CNOFF" && header != "STOFF" &&
      header != "STCOFF" && header != "STNOFF")
    throw Error(ErrorCode::bad_mesh, at_line(what, lines.line_number()) + ": OFF variant " + quoted(header) + " is not supported",
                "save the mesh as plain OFF, OBJ or PLY");
  std::string_view token = next_token(body, pos);
  if (token == "BINARY")
    throw Error(ErrorCode::bad_mesh, at_line(what, lines.line_number()) + ": binary OFF is not supported",
                "save the mesh as ASCII OFF, OBJ or PLY");
  if (token.empty()) {
    if (!content_line(body))
      throw Error(ErrorCode::bad_mesh, what + ": ends after the OFF header, before the vertex and face counts",
                  "the file is truncated; export it again");
    pos = 0;
    token = next_token(body, pos);
  }
  long counts[3] = {0, 0, 0};
  for (int k = 0; k < 2; ++k) {
    if (k > 0) token = next_token(body, pos);
    if (!parse_number(token, counts[k]) || counts[k] < 0)
      throw Error(ErrorCode::bad_mesh,
                  at_line(what, lines.line_number()) + ": expected the vertex and face counts, found " + quoted(token),
                  "the line after 'OFF' is '#vertices #faces #edges'");
  }
  const long max_count = static_cast<long>(text.size());  // every element takes at least one byte
  if (counts[0] > max_count || counts[1] > max_count)
    throw Error(ErrorCode::bad_mesh,
                at_line(what, lines.line_number()) + ": claims " + std::to_string(counts[0]) + " vertices and " +
                    std::to_string(counts[1]) + " faces, more than a file of " + std::to_string(text.size()) +
                    " bytes can hold",
                "the header is corrupt or the file is truncated");
  raw.positions.reserve(counts[0]);
  for (long v = 0; v < counts[0]; ++v) {
    if (!content_line(body))
      throw Error(ErrorCode::bad_mesh,
                  what + ": ends after " + std::to_string(v) + " of " + std::to_string(counts[0]) + " vertices",
                  "the file is truncated; export it again");
    pos = 0;
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      token = next_token(body, pos);
      if (!parse_number(token, p[k]))
        throw Error(ErrorCode::bad_mesh,
                    at_line(what, lines.line_number()) + ": vertex " + std::to_string(v) + " has " +
                        (token.empty() ? std::string("fewer than 3 coordinates") : "coordinate " + quoted(token) + ", not a number"),
                    "a vertex line is 'x y z'; the file may be corrupt");
      if (!std::isfinite(p[k]))
        throw Error(ErrorCode::bad_mesh,
                    at_line(what, lines.line_number()) + ": vertex " + std::to_string(v) + " has a non-finite coordinate " + quoted(token),
                    "fix or remove the vertex in the program that wrote the file");
    }
    raw.positions.push_back(p);
  }
  raw.names = {};
  raw.labels = {{}};
  std::vector<int> corners;
  for (long f = 0; f < counts[1]; ++f) {
    if (!content_line(body))
      throw Error(ErrorCode::bad_mesh,
                  what + ": ends after " + std::to_string(f) + " of " + std::to_string(counts[1]) + " faces",
                  "the file is truncated; export it again");
    pos = 0;
    long n = 0;
    token = next_token(body, pos);
    if (!parse_number(token, n) || n < 0 || n > counts[0] + 1000)
      throw Error(ErrorCode::bad_mesh,
                  at_line(what, lines.line_number()) + ": face " + std::to_string(f) + " starts with " + quoted(token) +
                      ", not a corner count",
                  "a face line is 'n i1 ... in' with 0-based vertex indices");
    corners.clear();
    for (long k = 0; k < n; ++k) {
      token = next_token(body, pos);
      long index = 0;
      if (!parse_number(token, index))
        throw Error(ErrorCode::bad_mesh,
                    at_line(what, lines.line_number()) + ": face " + std::to_string(f) + " has " + std::to_string(k) +
                        " of its " + std::to_string(n) + " corner indices",
                    "the face line is incomplete; the file may be corrupt");
      if (index < 0 || index >= counts[0])
        throw Error(ErrorCode::bad_mesh,
                    at_line(what, lines.line_number()) + ": face " + std::to_string(f) + " refers to vertex " +
                        std::to_string(index) + ", but the file has " + std::to_string(counts[0]) + " vertices",
                    "the file's indices are corrupt; re-export it");
      corners.push_back(static_cast<int>(index));
    }
    add_polygon(raw, corners, 0);
  }
  return raw;
}

}  // namespace pattern::detail

// Double-precision PLY reader: ASCII, binary little- and big-endian. Reads vertex x, y, z and the
// face element's vertex_indices (or vertex_index) list; every other element and property is
// skipped according to its declared type.
#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "io/import_mesh_internal.h"
#include "io/parse_number.h"
#include "pattern/error.h"

namespace pattern::detail {
namespace {

enum class Scalar { i8, u8, i16, u16, i32, u32, f32, f64 };

bool parse_scalar(std::string_view name, Scalar& out) {
  if (name == "char" || name == "int8") out = Scalar::i8;
  else if (name == "uchar" || name == "uint8") out = Scalar::u8;
  else if (name == "short" || name == "int16") out = Scalar::i16;
  else if (name == "ushort" || name == "uint16") out = Scalar::u16;
  else if (name == "int" || name == "int32") out = Scalar::i32;
  else if (name == "uint" || name == "uint32") out = Scalar::u32;
  else if (name == "float" || name == "float32") out = Scalar::f32;
  else if (name == "double" || name == "float64") out = Scalar::f64;
  else return false;
  return true;
}

int scalar_size(Scalar s) {
  switch (s) {
    case Scalar::i8:
    case Scalar::u8: return 1;
    case Scalar::i16:
    case Scalar::u16: return 2;
    case Scalar::i32:
    case Scalar::u32:
    case Scalar::f32: return 4;
    case Scalar::f64: return 8;
  }
  return 1;
}

struct Property {
  std::string name;
  bool is_list = false;
  Scalar count_type = Scalar::u8;
  Scalar type = Scalar::f32;
};

struct Element {
  std::string name;
  long count = 0;
  std::vector<Property> properties;
};

enum class Encoding { ascii, binary_le, binary_be };

class Cursor {
 public:
  Cursor(std::string_view bytes, size_t pos, Encoding encoding, const std::string& what)
      : bytes_(bytes), pos_(pos), encoding_(encoding), what_(what) {}

  double read(Scalar type, const std::string& context) {
    if (encoding_ == Encoding::ascii) return read_ascii(context);
    const int n = scalar_size(type);
    if (pos_ + n > bytes_.size())
      throw Error(ErrorCode::bad_mesh,
                  what_ + ": the binary data ends at byte " + std::to_string(bytes_.size()) + " while reading " + context,
                  "the file is truncated; export it again");
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, n);
    pos_ += n;
    const bool swap = (encoding_ == Encoding::binary_be) == (std::endian::native == std::endian::little);
    if (swap)
      for (int i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (type) {
      case Scalar::i8: return static_cast<std::int8_t>(b[0]);
      case Scalar::u8: return b[0];
      case Scalar::i16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
      case Scalar::u16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
      case Scalar::i32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
      case Scalar::u32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
      case Scalar::f32: { float v; std::memcpy(&v, b, 4); return v; }
      case Scalar::f64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0.0;
  }

 private:
  double read_ascii(const std::string& context) {
    while (pos_ < bytes_.size() && std::strchr(" \t\r\n", bytes_[pos_]) && bytes_[pos_] != '\0') ++pos_;
    const size_t start = pos_;
    while (pos_ < bytes_.size() && !std::strchr(" \t\r\n", bytes_[pos_])) ++pos_;
    if (start == pos_)
      throw Error(ErrorCode::bad_mesh, what_ + ": the ASCII data ends while reading " + context,
                  "the file is truncated; export it again");
    const std::string_view token = bytes_.substr(start, pos_ - start);
    double value = 0.0;
    if (!parse_number(token, value))
      throw Error(ErrorCode::bad_mesh,
                  what_ + ": '" + std::string(token.substr(0, 30)) + "' at byte " + std::to_string(start) +
                      " is not a number (" + context + ")",
                  "the file is corrupt; export it again");
    return value;
  }

  std::string_view bytes_;
  size_t pos_;
  Encoding encoding_;
  const std::string& what_;
};

bool is_end_header(std::string_view line) {
  while (!line.empty() && (line.back() == ' ' || line.back() == '\t' || line.back() == '\r')) line.remove_suffix(1);
  return line == "end_header";
}

bool is_text(unsigned char c) { return (c >= 0x20 && c <= 0x7e) || c == '\t' || c == '\r'; }

}  // namespace

PlyHeader split_ply_header(std::string_view bytes, const std::string& what) {
  PlyHeader header;
  size_t pos = 0;
  while (pos < bytes.size() && pos < ply_header_limit) {
    size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) end = bytes.size();
    const std::string_view line = bytes.substr(pos, end - pos);
    if (is_end_header(line)) {
      header.end_header_at = pos;
      header.data_start = std::min(end + 1, bytes.size());
      return header;
    }
    const size_t first = line.find_first_not_of(" \t");
    if (first != std::string_view::npos && line.substr(first, 10) == "end_header" &&
        (line.size() == first + 10 || line[first + 10] == ' ' || line[first + 10] == '\t' || line[first + 10] == '\r'))
      throw Error(ErrorCode::bad_mesh,
                  what + ", header line " + std::to_string(header.lines.size() + 1) + ": '" +
                      std::string(line.substr(0, std::min<size_t>(line.size(), 60))) +
                      "' is not a line of its own 'end_header'",
                  "the header must end with a line that is just 'end_header'; fix the line or export the file again");
    header.lines.push_back(line.ends_with('\r') ? line.substr(0, line.size() - 1) : line);
    pos = end + 1;
  }
  const std::string within =
      bytes.size() > ply_header_limit ? " in its first " + std::to_string(ply_header_limit) + " bytes" : "";
  throw Error(ErrorCode::bad_mesh, what + ": the PLY header has no 'end_header' line" + within,
              "the file is truncated or corrupt (its header must end with a line that is just 'end_header'); export it again");
}

RawMesh read_ply(std::string_view bytes, const std::string& what) {
  if (bytes.empty())
    throw Error(ErrorCode::bad_mesh, what + ": the file is empty", "export the mesh again; the file holds no data");
  if (bytes.substr(0, 3) != "ply")
    throw Error(ErrorCode::bad_mesh, what + ": does not start with 'ply', so it is not a PLY file",
                "check the file's extension: it must match its real format");
  const PlyHeader header = split_ply_header(bytes, what);

  Encoding encoding = Encoding::ascii;
  bool have_format = false;
  std::vector<Element> elements;
  for (size_t index = 0; index < header.lines.size(); ++index) {
    const std::string line(header.lines[index]);
    const int line_number = static_cast<int>(index) + 1;
    std::vector<std::string> words;
    for (size_t i = 0; i < line.size();) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
      if (j > i) words.push_back(line.substr(i, j - i));
      i = j;
    }
    // Comments are free text (some writers put UTF-8 there); they are never parsed.
    if (!words.empty() && (words[0] == "comment" || words[0] == "obj_info")) continue;
    const std::string where = what + ", header line " + std::to_string(line_number);
    for (size_t i = 0; i < line.size(); ++i)
      if (!is_text(static_cast<unsigned char>(line[i])))
        throw Error(ErrorCode::bad_mesh,
                    where + ": holds the byte " + std::to_string(static_cast<unsigned char>(line[i])) +
                        ", which is not text (a PLY header is text; if its 'end_header' line was lost, the header runs into the binary data)",
                    "the header is corrupt; export the file again");
    if (words.empty() || (index == 0 && words.size() == 1 && words[0] == "ply")) continue;
    if (words[0] == "format") {
      if (words.size() < 2) throw Error(ErrorCode::bad_mesh, where + ": 'format' without an encoding", "the header is corrupt");
      if (words[1] == "ascii") encoding = Encoding::ascii;
      else if (words[1] == "binary_little_endian") encoding = Encoding::binary_le;
      else if (words[1] == "binary_big_endian") encoding = Encoding::binary_be;
      else
        throw Error(ErrorCode::bad_mesh, where + ": unknown PLY encoding '" + words[1] + "'",
                    "PLY files are ascii, binary_little_endian or binary_big_endian");
      have_format = true;
    } else if (words[0] == "element") {
      long count = -1;
      if (words.size() < 3 || std::from_chars(words[2].data(), words[2].data() + words[2].size(), count).ec != std::errc() ||
          count < 0)
        throw Error(ErrorCode::bad_mesh, where + ": malformed element line '" + line + "'", "the header is corrupt");
      if (static_cast<size_t>(count) > bytes.size())
        throw Error(ErrorCode::bad_mesh,
                    where + ": element '" + words[1] + "' claims " + words[2] + " items, more than the file's " +
                        std::to_string(bytes.size()) + " bytes can hold",
                    "the header is corrupt or the file is truncated");
      elements.push_back({words[1], count, {}});
    } else if (words[0] == "property") {
      if (elements.empty()) throw Error(ErrorCode::bad_mesh, where + ": a property before any element", "the header is corrupt");
      Property p;
      bool ok = false;
      if (words.size() >= 5 && words[1] == "list") {
        p.is_list = true;
        ok = parse_scalar(words[2], p.count_type) && parse_scalar(words[3], p.type);
        p.name = words[4];
      } else if (words.size() >= 3) {
        ok = parse_scalar(words[1], p.type);
        p.name = words[2];
      }
      if (!ok) throw Error(ErrorCode::bad_mesh, where + ": malformed property line '" + line + "'", "the header is corrupt");
      elements.back().properties.push_back(p);
    } else {
      throw Error(ErrorCode::bad_mesh, where + ": unknown header keyword '" + words[0] + "'", "the header is corrupt");
    }
  }
  if (!have_format) throw Error(ErrorCode::bad_mesh, what + ": the PLY header has no 'format' line", "the header is corrupt");

  RawMesh raw;
  raw.reader = "ply (double)";
  raw.labels = {{}};
  Cursor cursor(bytes, header.data_start, encoding, what);
  std::vector<int> corners;
  bool have_vertices = false;
  for (const Element& element : elements) {
    const bool is_vertex = element.name == "vertex";
    const bool is_face = element.name == "face";
    int xyz[3] = {-1, -1, -1};
    int face_list = -1;
    for (int i = 0; i < static_cast<int>(element.properties.size()); ++i) {
      const Property& p = element.properties[i];
      if (is_vertex && !p.is_list) {
        if (p.name == "x") xyz[0] = i;
        if (p.name == "y") xyz[1] = i;
        if (p.name == "z") xyz[2] = i;
      }
      if (is_face && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) face_list = i;
    }
    if (is_vertex && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0))
      throw Error(ErrorCode::bad_mesh, what + ": the vertex element lacks an x, y or z property",
                  "only PLY files with vertex positions can be read");
    if (is_face && face_list < 0)
      throw Error(ErrorCode::bad_mesh, what + ": the face element has no vertex_indices list",
                  "only PLY files with indexed faces can be read");
    if (is_vertex) {
      have_vertices = true;
      raw.positions.resize(element.count, Vec3::Zero());
    }
    if (is_face && !have_vertices)
      throw Error(ErrorCode::bad_mesh, what + ": the face element comes before the vertex element", "re-export the mesh");
    for (long item = 0; item < element.count; ++item) {
      for (int i = 0; i < static_cast<int>(element.properties.size()); ++i) {
        const Property& p = element.properties[i];
        const std::string context = element.name + " " + std::to_string(item) + ", property " + p.name;
        if (!p.is_list) {
          const double value = cursor.read(p.type, context);
          for (int k = 0; k < 3; ++k)
            if (is_vertex && i == xyz[k]) {
              if (!std::isfinite(value))
                throw Error(ErrorCode::bad_mesh, what + ": vertex " + std::to_string(item) + " has a non-finite coordinate",
                            "fix or remove the vertex in the program that wrote the file");
              raw.positions[item][k] = value;
            }
          continue;
        }
        const double n = cursor.read(p.count_type, context + " (list size)");
        if (!(n >= 0 && n <= 1 << 20) || n != std::floor(n))
          throw Error(ErrorCode::bad_mesh, what + ": " + context + " has a list size of " + std::to_string(n),
                      "the file is corrupt; export it again");
        if (i == face_list) corners.clear();
        for (int k = 0; k < static_cast<int>(n); ++k) {
          const double value = cursor.read(p.type, context);
          if (i != face_list) continue;
          if (!(value >= 0 && value < static_cast<double>(raw.positions.size())) || value != std::floor(value))
            throw Error(ErrorCode::bad_mesh,
                        what + ": face " + std::to_string(item) + " refers to vertex " +
                            (value == std::floor(value) ? std::to_string(static_cast<long long>(value)) : std::to_string(value)) +
                            ", but the file has " + std::to_string(raw.positions.size()) + " vertices",
                        "the file's indices are corrupt; re-export it");
          corners.push_back(static_cast<int>(value));
        }
        if (i == face_list) add_polygon(raw, corners, 0);
      }
    }
  }
  return raw;
}

}  // namespace pattern::detail

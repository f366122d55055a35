#include "io/gltf_precheck.h"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <system_error>

#include "io/little_endian.h"
#include "io/markup_space.h"
#include "pattern/error.h"

namespace pattern::detail {
namespace {

// A binary glTF's JSON starts after its header: version 2's first chunk (magic, version,
// length, then chunks of length, type "JSON" first, data) or version 1's content (magic,
// version, length, content length, content format 0 for JSON, content).
constexpr size_t glb_json_offset = 20;

// The length of that JSON; nothing where the header does not say (assimp then refuses the
// file itself).
std::optional<std::uint64_t> glb_json_length(std::string_view header) {
  if (header.size() < glb_json_offset || header.substr(0, 4) != "glTF") return std::nullopt;
  const bool json = little_endian(header, 4, 4) == 1 ? little_endian(header, 16, 4) == 0 : header.substr(16, 4) == "JSON";
  if (!json) return std::nullopt;
  return little_endian(header, 12, 4);
}

// assimp's JSON parser (RapidJSON, in place) reads up to the first NUL and decodes escapes;
// this lexer reads the same strings the same way, keys and values alike, wherever they are, so
// that neither a duplicated key, an escaped one ("mime\u0054ype") nor bytes it does not validate
// (UTF-8) hide a value from the check. It does not validate the JSON: what RapidJSON refuses
// never reaches an image.
class Scan {
 public:
  Scan(std::string_view text, const std::string& what) : text_(text.substr(0, text.find('\0'))), what_(what) {}

  void run() {
    std::string last_key;
    bool key_pending = false;
    std::string value;
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (c == '"') {
        const size_t start = at_;
        if (!read_string(value)) return;  // not JSON: RapidJSON refuses it too
        // A string followed by ':' is a key.
        size_t next = at_;
        while (next < text_.size() && is_markup_space(text_[next])) ++next;
        if (next < text_.size() && text_[next] == ':') {
          last_key = value;
          key_pending = true;
        } else {
          if (key_pending) check_value(last_key, value, start);
          key_pending = false;
        }
        continue;
      }
      if (c == '{' || c == '[') {
        if (++depth_ > max_depth)
          throw Error(ErrorCode::bad_mesh,
                      what_ + ": its glTF JSON nests more than " + std::to_string(max_depth) + " deep at byte " +
                          std::to_string(at_) + "; assimp 5.2.4's parser would overflow its stack",
                      "the file is corrupt; export it again");
      } else if (c == '}' || c == ']') {
        if (depth_ > 0) --depth_;
        key_pending = false;
      } else if (c == ',') {
        key_pending = false;
      }
      ++at_;
    }
  }

 private:
  static constexpr int max_depth = 1000;  // a real glTF nests under 20 deep

  static int hex(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  }

  // The string at at_ (its opening quote), decoded: a code point above 0x7f becomes 'x' (only
  // ASCII and NUL matter here). False where it does not end or holds a bad escape.
  bool read_string(std::string& out) {
    out.clear();
    ++at_;
    while (at_ < text_.size()) {
      const char c = text_[at_++];
      if (c == '"') return true;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (at_ >= text_.size()) return false;
      const char e = text_[at_++];
      switch (e) {
        case '"': case '\\': case '/': out += e; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          if (at_ + 4 > text_.size()) return false;
          int code = 0;
          for (int k = 0; k < 4; ++k) {
            const int h = hex(text_[at_ + k]);
            if (h < 0) return false;
            code = code * 16 + h;
          }
          at_ += 4;
          out += code < 0x80 ? static_cast<char>(code) : 'x';
          break;
        }
        default: return false;
      }
    }
    return false;
  }

  // A string as assimp copies it, as a C string: up to its first NUL.
  static std::string c_string(const std::string& s) { return s.substr(0, s.find('\0')); }

  // Up to 40 characters, non-printable bytes as \xNN.
  static std::string shown(const std::string& s) {
    std::string out;
    for (size_t i = 0; i < s.size() && i < 40; ++i) {
      const auto c = static_cast<unsigned char>(s[i]);
      if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') {
        out += static_cast<char>(c);
      } else {
        static const char* digits = "0123456789abcdef";
        out += "\\x";
        out += digits[c >> 4];
        out += digits[c & 15];
      }
    }
    return s.size() > 40 ? out + "..." : out;
  }

  [[noreturn]] void refuse(const std::string& key, const std::string& value, size_t start, const std::string& why) const {
    throw Error(ErrorCode::bad_mesh,
                what_ + ": the glTF \"" + shown(key) + "\" at byte " + std::to_string(start) + ", \"" + shown(value) + "\", " +
                    why + "; assimp 5.2.4 crashes on it",
                "give images the MIME type image/png or image/jpeg and data URIs the form data:<type>/<subtype>;base64,"
                "...; or export the file again");
  }

  void check_type(const std::string& key, const std::string& value, const std::string& type, size_t start) const {
    const std::string t = c_string(type);
    if (!t.empty() && t.find('/') == std::string::npos) refuse(key, value, start, "names a MIME type without a subtype");
  }

  void check_value(const std::string& key, const std::string& value, size_t start) const {
    if (key == "mimeType") check_type(key, value, value, start);
    if (key != "uri") return;
    const std::string uri = c_string(value);
    // assimp takes a URI starting with 0x10 as one it parsed already, and reads offsets from it.
    if (!uri.empty() && uri[0] == '\x10') refuse(key, value, start, "starts with the byte 0x10");
    if (uri.compare(0, 5, "data:") != 0) return;
    // assimp keeps the offsets of a data URI's parts in chars: past 127 they turn negative.
    const size_t comma = uri.find(',');
    if (comma != std::string::npos && comma > 127) refuse(key, value, start, "puts its data past byte 127");
    check_type(key, value, uri.substr(5, uri.find_first_of(";,", 5) - 5), start);
  }

  std::string_view text_;
  const std::string& what_;
  size_t at_ = 0;
  int depth_ = 0;
};

}  // namespace

void check_gltf_before_assimp(std::string_view text, const std::string& what) { Scan(text, what).run(); }

void check_glb_before_assimp(std::string_view bytes, const std::string& what) {
  const auto length = glb_json_length(bytes);
  if (!length || *length > bytes.size() - glb_json_offset) return;
  Scan(bytes.substr(glb_json_offset, *length), what).run();
}

void check_glb_file_before_assimp(const std::filesystem::path& file, const std::string& what) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return;  // assimp says why it cannot read it
  // The header and the JSON only: the binary chunk may be most of the file.
  std::string head(glb_json_offset, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  const auto length = glb_json_length(head);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (!length || ec || *length > size - std::min<std::uintmax_t>(size, glb_json_offset)) return;
  head.resize(glb_json_offset + static_cast<size_t>(*length));
  in.read(head.data() + glb_json_offset, static_cast<std::streamsize>(*length));
  head.resize(glb_json_offset + static_cast<size_t>(in.gcount()));
  check_glb_before_assimp(head, what);
}

}  // namespace pattern::detail

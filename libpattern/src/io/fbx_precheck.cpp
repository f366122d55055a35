#include "io/fbx_precheck.h"

#include <cstdint>
#include <optional>

#include "io/corrupt_file.h"
#include "io/little_endian.h"

namespace pattern::detail {
namespace {

// Deflate codes a run of 258 bytes in 2 bits at best, so inflating k bytes gives at most
// 1032 k (zlib's header and checksum only lower that).
constexpr std::uint64_t deflate_ratio_max = 1032;
// Mesh data compresses 2 to 10 times; a file whose compressed arrays declare more than this
// many times its own size (plus a floor for small files) is a zip bomb, not a mesh.
constexpr std::uint64_t declared_per_file_byte_max = 64;
constexpr std::uint64_t declared_floor = 64ull << 20;
constexpr int max_depth = 1000;

class FbxScan {
 public:
  // assimp reads the file into a buffer one byte longer, a NUL at its end, and tokenizes all of
  // it: a last record may end on that byte, and is walked as assimp walks it.
  FbxScan(std::string_view bytes, const std::string& what)
      : bytes_(bytes), size_(bytes.size() + 1), what_(what),
        declared_max_(declared_floor + declared_per_file_byte_max * bytes.size()) {}

  void run() {
    constexpr std::string_view magic = "Kaydara FBX Binary";
    constexpr size_t header = 27;  // magic, 5 bytes, the version
    if (bytes_.size() < header || bytes_.substr(0, magic.size()) != magic) return;
    wide_ = little_endian(bytes_, 23, 4) >= 7500;  // 64-bit record offsets from version 7500
    size_t at = header;
    while (at < size_) {
      const std::optional<bool> more = record(at, size_, 1);
      if (!more || !*more) return;
    }
  }

 private:
  unsigned char byte(size_t i) const { return i < bytes_.size() ? static_cast<unsigned char>(bytes_[i]) : 0; }

  // The little-endian word at `at` (4 bytes, or 8 where `wide`), if it ends by `end`; `at`
  // moves past it. Not little_endian.h's: it reads 8 bytes, and the NUL after the file.
  std::optional<std::uint64_t> word(size_t& at, size_t end, bool wide) const {
    const size_t n = wide ? 8 : 4;
    if (end < at || end - at < n) return std::nullopt;
    std::uint64_t v = 0;
    for (size_t k = 0; k < n; ++k) v |= static_cast<std::uint64_t>(byte(at + k)) << (8 * k);
    at += n;
    return v;
  }

  // The record at `at`, read by assimp's ReadScope within [at, end): true where it was read
  // (`at` is then its end), false at a zero end offset (the file's footer; `at` past the word),
  // nothing where the tokenizer refuses it.
  std::optional<bool> record(size_t& at, size_t end, int depth) {
    const size_t start = at;
    const auto end_offset = word(at, end, wide_);
    if (!end_offset) return std::nullopt;
    if (*end_offset == 0) return false;
    if (*end_offset > size_ || *end_offset < at) return std::nullopt;
    const auto property_count = word(at, end, wide_);
    const auto property_length = word(at, end, wide_);
    if (!property_count || !property_length || at >= end) return std::nullopt;
    const size_t name_length = byte(at++);
    if (end - at < name_length) return std::nullopt;
    std::string name;
    for (size_t k = 0; k < name_length; ++k) name += static_cast<char>(byte(at + k));
    at += name_length;
    if (*property_length > end - at) return std::nullopt;
    const size_t properties_end = at + static_cast<size_t>(*property_length);
    for (std::uint64_t i = 0; i < *property_count; ++i)
      if (!property(at, properties_end, name, start)) return std::nullopt;
    if (at != properties_end) return std::nullopt;
    const size_t sentinel = wide_ ? 25 : 13;
    const auto record_end = static_cast<size_t>(*end_offset);
    if (at < record_end) {
      if (record_end - at < sentinel) return std::nullopt;
      if (depth >= max_depth)
        throw corrupt(what_,
                      "its FBX records nest more than " + std::to_string(max_depth) + " deep at byte " +
                          std::to_string(start) + " ('" + name +
                          "'); assimp 5.2.4 reads them by recursion, which a deep enough file overflows",
                      "the file is corrupt (a real file nests under 20 deep); export it again");
      const size_t children_end = record_end - sentinel;
      // A child with a zero end offset (false) does not end the list: assimp's loop goes on
      // past its word, and so does this one; only a child the tokenizer refuses does.
      while (at < children_end)
        if (!record(at, children_end, depth + 1).has_value()) return std::nullopt;
      at = record_end;  // past the sentinel, which the tokenizer checks
    }
    return at == record_end ? std::optional<bool>(true) : std::nullopt;
  }

  // One property of record `name` (at byte `record_at`), as assimp's ReadData reads it: false
  // where the tokenizer refuses it.
  bool property(size_t& at, size_t end, const std::string& name, size_t record_at) {
    if (at >= end) return false;
    const char type = static_cast<char>(byte(at++));
    size_t size = 0;
    switch (type) {
      case 'C': size = 1; break;
      case 'Y': size = 2; break;
      case 'I': case 'F': size = 4; break;
      case 'D': case 'L': size = 8; break;
      case 'b': at = end; return true;  // assimp takes the rest of the list
      case 'R': case 'S': {
        const auto length = word(at, end, false);
        if (!length) return false;
        size = static_cast<size_t>(*length);
        break;
      }
      case 'f': case 'i': case 'd': case 'l': case 'c': {
        const size_t array_at = at - 1;
        const auto count = word(at, end, false), encoding = word(at, end, false), compressed = word(at, end, false);
        if (!count || !encoding || !compressed) return false;
        const std::uint64_t stride = type == 'c' ? 1 : type == 'f' || type == 'i' ? 4 : 8;
        if (*encoding == 1) compressed_array(array_at, name, record_at, *count, *count * stride, *compressed);
        size = static_cast<size_t>(*compressed);
        break;
      }
      default: return false;
    }
    if (end - at < size) return false;
    at += size;
    return true;
  }

  // assimp allocates a compressed array's declared bytes (its count times the value's size, in
  // 32 bits: up to 4 GB) as it parses the array, and zeroes them before it inflates into them.
  // The check counts them in 64 bits ('c' arrays at a byte a value, which assimp does not size).
  void compressed_array(size_t array_at, const std::string& name, size_t record_at, std::uint64_t count,
                        std::uint64_t bytes, std::uint64_t compressed) {
    const auto here = [&] {
      return "the FBX array at byte " + std::to_string(array_at) + " (in '" + name + "' at byte " +
             std::to_string(record_at) + ") declares " + std::to_string(count) + " values (" + std::to_string(bytes) +
             " bytes)";
    };
    if (bytes > deflate_ratio_max * compressed)
      throw corrupt(what_, here() + " in " + std::to_string(compressed) + " compressed bytes, more than deflate can hold (" +
                               std::to_string(deflate_ratio_max) +
                               " to 1); assimp 5.2.4 would allocate and zero a buffer for them before inflating");
    declared_ += bytes;
    if (declared_ > declared_max_)
      throw corrupt(what_,
                    here() + ", which brings its compressed arrays to " + std::to_string(declared_) +
                        " bytes, more than " + std::to_string(declared_floor >> 20) + " MiB plus " +
                        std::to_string(declared_per_file_byte_max) + " times the file's " +
                        std::to_string(bytes_.size()) + " bytes: assimp 5.2.4 would allocate each as it parses it",
                    "the file is a zip bomb or corrupt; if it is a real mesh, export it with uncompressed arrays, or "
                    "as OBJ or PLY");
  }

  std::string_view bytes_;
  size_t size_;  // the bytes assimp tokenizes: the file's and its NUL
  const std::string& what_;
  std::uint64_t declared_max_;
  std::uint64_t declared_ = 0;  // the compressed arrays' declared bytes so far
  bool wide_ = false;
};

}  // namespace

void check_fbx_before_assimp(std::string_view bytes, const std::string& what) { FbxScan(bytes, what).run(); }

}  // namespace pattern::detail

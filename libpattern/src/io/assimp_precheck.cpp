// The size checks made before assimp reads a COLLADA or 3DS file (see assimp_precheck.h for why).
// They read only what assimp 5.2.4 trusts (its ColladaParser and 3DSLoader were read for this),
// never refuse what a real exporter writes, and cost one pass over the bytes.
#include "io/assimp_precheck.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <vector>

#include "io/corrupt_file.h"
#include "io/little_endian.h"
#include "io/markup_space.h"
#include "pattern/error.h"

namespace pattern::detail {
namespace {

constexpr std::uint64_t saturated = std::numeric_limits<std::uint64_t>::max();

std::uint64_t times(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > saturated / a) return saturated;
  return a * b;
}

std::uint64_t plus(std::uint64_t a, std::uint64_t b) { return b > saturated - a ? saturated : a + b; }

// ---------------------------------------------------------------------------------------------
// COLLADA

// The value of attribute `name` in the attribute text of a start tag, if it is there.
std::optional<std::string_view> attribute(std::string_view attributes, std::string_view name) {
  size_t i = 0;
  while (i < attributes.size()) {
    while (i < attributes.size() && (is_markup_space(attributes[i]) || attributes[i] == '/')) ++i;
    const size_t name_start = i;
    while (i < attributes.size() && attributes[i] != '=' && !is_markup_space(attributes[i])) ++i;
    const std::string_view key = attributes.substr(name_start, i - name_start);
    while (i < attributes.size() && is_markup_space(attributes[i])) ++i;
    if (i >= attributes.size() || attributes[i] != '=') continue;
    ++i;
    while (i < attributes.size() && is_markup_space(attributes[i])) ++i;
    if (i >= attributes.size() || (attributes[i] != '"' && attributes[i] != '\'')) return std::nullopt;
    const char quote = attributes[i++];
    const size_t value_start = i;
    while (i < attributes.size() && attributes[i] != quote) ++i;
    if (key == name) return attributes.substr(value_start, i - value_start);
    ++i;
  }
  return std::nullopt;
}

// A count attribute as pugixml reads it for assimp (spaces, a sign, decimal or 0x hex), but
// saturating instead of clamping, so that no clamped value can slip under a bound. Negative is 0.
std::uint64_t count_value(std::string_view value, std::string_view element, size_t at, const std::string& what) {
  // pugixml expands character references inside attribute values before assimp reads them; a
  // count spelled with them is refused rather than decoded (no exporter writes one).
  if (value.find('&') != std::string_view::npos)
    throw corrupt(what, "<" + std::string(element) + "> at byte " + std::to_string(at) +
                            " spells a count or offset with an XML character reference ('" + std::string(value) + "')");
  size_t i = 0;
  while (i < value.size() && is_markup_space(value[i])) ++i;
  bool negative = false;
  if (i < value.size() && (value[i] == '-' || value[i] == '+')) negative = value[i++] == '-';
  int base = 10;
  if (i + 1 < value.size() && value[i] == '0' && (value[i + 1] == 'x' || value[i + 1] == 'X')) {
    base = 16;
    i += 2;
  }
  std::uint64_t n = 0;
  for (; i < value.size(); ++i) {
    const char c = value[i];
    int digit = -1;
    if (c >= '0' && c <= '9') digit = c - '0';
    else if (base == 16 && c >= 'a' && c <= 'f') digit = c - 'a' + 10;
    else if (base == 16 && c >= 'A' && c <= 'F') digit = c - 'A' + 10;
    if (digit < 0) break;
    n = plus(times(n, static_cast<std::uint64_t>(base)), static_cast<std::uint64_t>(digit));
  }
  return negative ? 0 : n;
}

bool is_data_array(std::string_view name) {
  return name == "float_array" || name == "int_array" || name == "bool_array" || name == "IDREF_array" ||
         name == "Name_array" || name == "SIDREF_array" || name == "token_array";
}

// Indices per primitive that assimp multiplies the count by when it reserves the index list.
std::optional<std::uint64_t> points_per_primitive(std::string_view name) {
  if (name == "triangles") return 3;
  if (name == "lines") return 2;
  if (name == "polylist" || name == "polygons" || name == "linestrips" || name == "trifans" || name == "tristrips")
    return 1;
  return std::nullopt;
}

// assimp reads a <p> with strtol10 and skips only spaces, tabs and line ends between numbers;
// any other character is never consumed, and it appends zeros until memory runs out.
bool is_index_text(char c) {
  return (c >= '0' && c <= '9') || c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '+' ||
         c == '-';
}

// Calls take(n) for every run of decimal digits in t, saturating (assimp's strtoul10 reads
// decimal digits only, and so does its reader of <v>).
template <class Take>
void each_number(std::string_view t, Take&& take) {
  std::uint64_t n = 0;
  bool in_number = false;
  for (const char c : t) {
    if (c >= '0' && c <= '9') {
      n = plus(times(n, 10), static_cast<std::uint64_t>(c - '0'));
      in_number = true;
    } else if (in_number) {
      take(n);
      n = 0;
      in_number = false;
    }
  }
  if (in_number) take(n);
}

std::string byte_text(char c) {
  const auto b = static_cast<unsigned char>(c);
  const std::string code = "byte " + std::to_string(b);
  return b >= 0x21 && b <= 0x7e ? "'" + std::string(1, c) + "' (" + code + ")" : "the " + code;
}

// An <accessor>: assimp reads element i's components at offset + i x stride + (a <param>'s
// position) in its source array, for every i below count, without comparing that with the
// array's size (a count="0" array read through a count="6" accessor was a SEGV in the tool).
struct Accessor {
  size_t at = 0;
  std::string owner;  // the id of the <source> holding it
  std::string source;
  std::uint64_t count = 0;
  std::uint64_t offset = 0;
  std::uint64_t stride = 1;
  std::uint64_t params = 0;
};

// A skin's <vertex_weights>: assimp's loader reads <v> as (joint, weight) pairs and uses them, and
// each mesh vertex's entry, without bounds: a joint index past the joints was a SEGV in the
// tool, a weight index past the weights an assertion abort, fewer entries than vertices a SEGV.
struct Weights {
  size_t at = 0;
  std::uint64_t count = 0;
  std::string mesh;  // the skin's source (a geometry id)
  std::string joints, weights;  // the sources of its JOINT and WEIGHT inputs
  std::uint64_t numbers = 0, largest_joint = 0, largest_weight = 0;
};

// One primitive element (<triangles>, <polylist>, ...) being read.
struct Primitive {
  std::string name;
  size_t at = 0;
  std::uint64_t count = 0;
  std::uint64_t largest_offset = 0;
  std::uint64_t vcount_sum = 0;
};

class ColladaScan {
 public:
  ColladaScan(std::string_view bytes, const std::string& what) : bytes_(bytes), what_(what), size_(bytes.size()) {}

  void run() {
    size_t i = 0;
    while (i < bytes_.size()) {
      const size_t lt = bytes_.find('<', i);
      text(bytes_.substr(i, (lt == std::string_view::npos ? bytes_.size() : lt) - i), i);
      if (lt == std::string_view::npos) break;
      i = markup(lt);
    }
    for (const Accessor& a : accessors_) check_accessor(a);
    for (const Weights& w : weights_done_) check_weights(w);
  }

 private:
  // Markup starting at `lt`; returns the first byte after it. Anything left unclosed ends the
  // scan: the XML parser then refuses the file itself.
  size_t markup(size_t lt) {
    const std::string_view rest = bytes_.substr(lt);
    auto skip_to = [&](std::string_view end) {
      const size_t e = bytes_.find(end, lt);
      return e == std::string_view::npos ? bytes_.size() : e + end.size();
    };
    if (rest.starts_with("<!--")) return skip_to("-->");
    if (rest.starts_with("<![CDATA[")) {
      const size_t e = bytes_.find("]]>", lt);
      const size_t body = lt + 9;
      text(bytes_.substr(body, (e == std::string_view::npos ? bytes_.size() : e) - body), body);
      return e == std::string_view::npos ? bytes_.size() : e + 3;
    }
    if (rest.starts_with("<?")) return skip_to("?>");
    if (rest.starts_with("<!")) return skip_to(">");
    // A tag: its end is the first '>' outside a quoted attribute value.
    size_t e = lt + 1;
    char quote = 0;
    for (; e < bytes_.size(); ++e) {
      const char c = bytes_[e];
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '>') {
        break;
      }
    }
    if (e >= bytes_.size()) return bytes_.size();
    std::string_view tag = bytes_.substr(lt + 1, e - lt - 1);
    const bool closing = !tag.empty() && tag.front() == '/';
    if (closing) tag.remove_prefix(1);
    size_t name_end = 0;
    while (name_end < tag.size() && !is_markup_space(tag[name_end]) && tag[name_end] != '/') ++name_end;
    const std::string_view name = tag.substr(0, name_end);
    if (closing) {
      end_element(name);
    } else {
      start_element(name, tag.substr(name_end), lt);
      if (!tag.empty() && tag.back() == '/') end_element(name);
    }
    return e + 1;
  }

  void start_element(std::string_view name, std::string_view attributes, size_t at) {
    auto count_of = [&](std::string_view key) -> std::optional<std::uint64_t> {
      const auto value = attribute(attributes, key);
      if (!value) return std::nullopt;
      return count_value(*value, name, at, what_);
    };
    if (name == "input") {
      const std::string semantic(attribute(attributes, "semantic").value_or(""));
      const std::string_view source = attribute(attributes, "source").value_or("");
      const std::string id(source.starts_with("#") ? source.substr(1) : source);
      if (in_vertices_ && semantic == "POSITION") positions_of_.emplace(geometry_, id);
      if (weights_ && semantic == "JOINT") weights_->joints = id;
      if (weights_ && semantic == "WEIGHT") weights_->weights = id;
      if (primitive_)
        if (const auto offset = count_of("offset"))
          primitive_->largest_offset = std::max(primitive_->largest_offset, *offset);
      return;
    }
    if (name == "geometry") {
      geometry_ = attribute(attributes, "id").value_or("");
    } else if (name == "vertices") {
      in_vertices_ = true;
    } else if (name == "source") {
      source_ = attribute(attributes, "id").value_or("");
    } else if (name == "skin") {
      const std::string_view source = attribute(attributes, "source").value_or("");
      skin_ = source.starts_with("#") ? source.substr(1) : source;
    } else if (name == "v" && weights_) {
      in_v_ = true;
    } else if (is_data_array(name)) {
      // Every value takes at least one byte, so no array can hold more values than the file has bytes.
      const std::uint64_t count = count_of("count").value_or(0);
      if (count > size_)
        throw corrupt(what_, "<" + std::string(name) + "> at byte " + std::to_string(at) + " declares count=" +
                                 std::to_string(count) + ", more values than the file has bytes (" +
                                 std::to_string(size_) + ")");
      // assimp keeps the last array of an id; the smallest count of an id is the safe bound.
      if (const auto id = attribute(attributes, "id")) {
        const auto [it, inserted] = arrays_.emplace(std::string(*id), count);
        if (!inserted) it->second = std::min(it->second, count);
      }
    } else if (name == "accessor") {
      // assimp reads this count as a signed int and compares indices with it unsigned.
      const auto count = attribute(attributes, "count");
      if (count && count->find('-') != std::string_view::npos)
        throw corrupt(what_, "<accessor> at byte " + std::to_string(at) + " declares a negative count ('" +
                                 std::string(*count) + "')");
      accessor_ = Accessor{at, source_, std::string(attribute(attributes, "source").value_or("")),
                           count ? count_value(*count, name, at, what_) : 0, count_of("offset").value_or(0),
                           count_of("stride").value_or(1), 0};
    } else if (name == "param" && accessor_) {
      ++accessor_->params;
    } else if (points_per_primitive(name)) {
      primitive_ = Primitive{std::string(name), at, count_of("count").value_or(0), 0, 0};
    } else if (name == "vertex_weights") {
      // assimp resizes its per-vertex weight counts to this before reading a <vcount> entry.
      const std::uint64_t count = count_of("count").value_or(0);
      if (count > size_)
        throw corrupt(what_, "<vertex_weights> at byte " + std::to_string(at) + " declares count=" +
                                 std::to_string(count) + ", more vertices than the file has bytes (" +
                                 std::to_string(size_) + ")");
      weights_ = Weights{at, count, skin_, "", "", 0, 0, 0};
    } else if (name == "vcount") {
      vcount_at_ = at;
      vcount_sum_ = 0;
    } else if (name == "p") {
      p_at_ = at;
    }
  }

  void end_element(std::string_view name) {
    if (name == "accessor" && accessor_) {
      accessors_.push_back(*accessor_);
      if (!accessor_->owner.empty()) source_count_.emplace(accessor_->owner, accessor_->count);
      accessor_.reset();
    } else if (name == "geometry") {
      geometry_.clear();
    } else if (name == "vertices") {
      in_vertices_ = false;
    } else if (name == "source") {
      source_.clear();
    } else if (name == "v") {
      in_v_ = false;
    } else if (name == "vertex_weights" && weights_) {
      weights_done_.push_back(*weights_);
      weights_.reset();
    } else if (name == "p") {
      p_at_.reset();
    } else if (name == "vcount" && vcount_at_) {
      // Each counted index (or joint-weight pair) takes at least a byte of <p> (or <v>).
      if (vcount_sum_ > size_)
        throw corrupt(what_, "<vcount> at byte " + std::to_string(*vcount_at_) + " counts " +
                                 std::to_string(vcount_sum_) + " indices in all, more than the file has bytes (" +
                                 std::to_string(size_) + ")");
      if (primitive_) primitive_->vcount_sum = plus(primitive_->vcount_sum, vcount_sum_);
      vcount_at_.reset();
    } else if (primitive_ && name == primitive_->name) {
      check_primitive(*primitive_);
      primitive_.reset();
    }
  }

  // assimp reserves count x points per primitive (the <vcount> sum for a polylist) x index stride
  // indices of 8 bytes before it reads <p>; each index takes at least a byte of the file.
  void check_primitive(const Primitive& p) const {
    const std::uint64_t stride = plus(p.largest_offset, 1);
    const std::uint64_t points = p.name == "polylist" ? std::max(p.count, p.vcount_sum)
                                                      : times(p.count, *points_per_primitive(p.name));
    const std::uint64_t indices = times(points, stride);
    if (indices > size_)
      throw corrupt(what_, "<" + p.name + "> at byte " + std::to_string(p.at) + " declares count=" +
                               std::to_string(p.count) + (p.name == "polylist" ? " and a <vcount> sum of " +
                                                                                    std::to_string(p.vcount_sum)
                                                                              : std::string()) +
                               " with an index stride of " +
                               (stride == saturated ? "overflow" : std::to_string(stride)) +
                               " (its inputs' largest offset + 1), more indices than the file has bytes (" +
                               std::to_string(size_) + ")");
  }

  void check_accessor(const Accessor& a) const {
    if (a.count == 0 || a.source.size() < 2 || a.source.front() != '#') return;
    const auto array = arrays_.find(a.source.substr(1));
    if (array == arrays_.end()) return;  // assimp refuses a reference it cannot resolve
    // The last element's components end at offset + (count - 1) x stride + (number of params).
    const std::uint64_t end = plus(plus(a.offset, times(a.count - 1, a.stride)), std::max<std::uint64_t>(a.params, 1));
    if (end > array->second)
      throw corrupt(what_, "<accessor> at byte " + std::to_string(a.at) + " reads " + std::to_string(a.count) +
                               " elements of " + std::to_string(std::max<std::uint64_t>(a.params, 1)) +
                               " values (stride " + std::to_string(a.stride) + ", offset " + std::to_string(a.offset) +
                               ") from '" + a.source + "', which declares only " + std::to_string(array->second) +
                               " values");
  }

  void check_weights(const Weights& w) const {
    auto count_of = [&](const std::string& source) -> std::optional<std::uint64_t> {
      const auto it = source_count_.find(source);
      return it == source_count_.end() ? std::nullopt : std::optional<std::uint64_t>(it->second);
    };
    const std::string here = "<vertex_weights> at byte " + std::to_string(w.at);
    if (const auto joints = count_of(w.joints); joints && w.numbers >= 1 && w.largest_joint >= *joints)
      throw corrupt(what_, here + ": its <v> names joint " + std::to_string(w.largest_joint) + ", but '#" + w.joints +
                               "' has " + std::to_string(*joints));
    if (const auto weights = count_of(w.weights); weights && w.numbers >= 2 && w.largest_weight >= *weights)
      throw corrupt(what_, here + ": its <v> names weight " + std::to_string(w.largest_weight) + ", but '#" +
                               w.weights + "' has " + std::to_string(*weights));
    const auto positions = positions_of_.find(w.mesh);
    if (positions == positions_of_.end()) return;
    if (const auto vertices = count_of(positions->second); vertices && w.count < *vertices)
      throw corrupt(what_, here + " declares count=" + std::to_string(w.count) + ", but its mesh '#" + w.mesh +
                               "' has " + std::to_string(*vertices) + " vertices (one entry each)");
  }

  void text(std::string_view t, size_t at) {
    // (joint, weight) pairs, as assimp reads them: every run of digits is one number.
    if (in_v_ && weights_)
      each_number(t, [&](std::uint64_t n) {
        std::uint64_t& largest = weights_->numbers % 2 == 0 ? weights_->largest_joint : weights_->largest_weight;
        largest = std::max(largest, n);
        ++weights_->numbers;
      });
    if (p_at_) {
      for (size_t k = 0; k < t.size(); ++k)
        if (!is_index_text(t[k]))
          throw corrupt(what_,
                        "<p> at byte " + std::to_string(*p_at_) + " holds " + byte_text(t[k]) + " at byte " +
                            std::to_string(at + k) + ", which is not part of an index list (digits, signs, spaces)",
                        "the file is corrupt (assimp would never get past this byte); export it again");
    }
    // assimp reads only the first text run of a <vcount> (pugixml's first text child), so summing
    // every run, also those after a comment or CDATA inside it, can only over-count: the bound holds.
    if (vcount_at_) each_number(t, [&](std::uint64_t n) { vcount_sum_ = plus(vcount_sum_, n); });
  }

  std::string_view bytes_;
  const std::string& what_;
  std::uint64_t size_;
  std::map<std::string, std::uint64_t> arrays_;  // data array id -> declared count
  std::map<std::string, std::uint64_t> source_count_;  // <source> id -> its accessor's count
  std::map<std::string, std::string> positions_of_;    // geometry id -> its POSITION source id
  std::string geometry_, source_, skin_;                // the enclosing ones, while open
  bool in_vertices_ = false;
  bool in_v_ = false;
  std::optional<Weights> weights_;
  std::vector<Weights> weights_done_;
  std::vector<Accessor> accessors_;
  std::optional<Accessor> accessor_;
  std::optional<Primitive> primitive_;
  std::optional<size_t> vcount_at_;  // the open <vcount>, and the sum of its counts so far
  std::uint64_t vcount_sum_ = 0;
  std::optional<size_t> p_at_;
};

// ---------------------------------------------------------------------------------------------
// 3DS: chunks of a 2-byte id and a 4-byte length (header included), little-endian.

constexpr size_t chunk_header = 6;

// What assimp's 3DSLoader does with a chunk's body (following its parse functions).
enum class ChunkBody {
  children,              // chunks
  name_then_children,    // a NUL-terminated name, then chunks
  counted,               // a count, then that many elements
  counted_then_children, // a count, that many elements, then chunks
  name_then_counted,     // a NUL-terminated name, then a count and that many elements
};

// A count of `width` bytes at `count_at` bytes into the body (or after the name) and, from
// `data_at` bytes into it, that many elements of at least `element` bytes.
struct ChunkCount {
  size_t count_at = 0;
  int width = 2;
  size_t data_at = 2;
  std::uint64_t element = 0;
  const char* elements = "";
};

// The chunks assimp reads, each with the chunks it is read inside ([parent_first, parent_last];
// 0 is the file itself). The walk descends only into these, so its depth stays bounded (a chunk
// nested in itself a thousand times is not descended into, as assimp does not).
struct ChunkKind {
  std::uint16_t id;
  const char* name;
  std::uint16_t parent_first, parent_last;
  ChunkBody body;
  ChunkCount count{};
};

// Keyframe nodes (0xb002 to 0xb007) hold tracks: 10 bytes of flags, the key count (uint32; uint16
// and 2 more bytes for scale), then keys of a uint32 frame, uint16 spline flags and the value.
// assimp reserves the count before it reads a key (3e9 keys, 73 GB, in one fuzzed file).
constexpr ChunkKind chunk_kinds[] = {
    {0x4d4d, "main", 0, 0, ChunkBody::children},
    {0x3d3d, "editor", 0x4d4d, 0x4d4d, ChunkBody::children},
    {0xb000, "keyframer", 0x4d4d, 0x4d4d, ChunkBody::children},
    {0x4000, "object", 0x3d3d, 0x3d3d, ChunkBody::name_then_children},
    {0x4100, "triangle mesh", 0x4000, 0x4000, ChunkBody::children},
    {0x4110, "vertex list", 0x4100, 0x4100, ChunkBody::counted, {0, 2, 2, 12, "vertices"}},
    {0x4120, "face list", 0x4100, 0x4100, ChunkBody::counted_then_children, {0, 2, 2, 8, "faces"}},
    {0x4140, "texture coordinate list", 0x4100, 0x4100, ChunkBody::counted, {0, 2, 2, 8, "texture coordinates"}},
    {0x4130, "face material list", 0x4120, 0x4120, ChunkBody::name_then_counted, {0, 2, 2, 2, "face indices"}},
    {0xb002, "keyframe node", 0xb000, 0xb000, ChunkBody::children},
    {0xb003, "keyframe node", 0xb000, 0xb000, ChunkBody::children},
    {0xb004, "keyframe node", 0xb000, 0xb000, ChunkBody::children},
    {0xb005, "keyframe node", 0xb000, 0xb000, ChunkBody::children},
    {0xb006, "keyframe node", 0xb000, 0xb000, ChunkBody::children},
    {0xb007, "keyframe node", 0xb000, 0xb000, ChunkBody::children},
    {0xb020, "position track", 0xb002, 0xb007, ChunkBody::counted, {10, 4, 14, 4 + 2 + 12, "keys"}},
    {0xb021, "rotation track", 0xb002, 0xb007, ChunkBody::counted, {10, 4, 14, 4 + 2 + 16, "keys"}},
    {0xb022, "scale track", 0xb002, 0xb007, ChunkBody::counted, {10, 2, 14, 4 + 2 + 12, "keys"}},
    {0xb024, "roll track", 0xb002, 0xb007, ChunkBody::counted, {10, 4, 14, 4 + 2 + 4, "keys"}},
};

const ChunkKind* chunk_kind(std::uint16_t id) {
  for (const ChunkKind& kind : chunk_kinds)
    if (kind.id == id) return &kind;
  return nullptr;
}

std::string chunk_name(std::uint16_t id) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string code = "0x";
  for (int shift = 12; shift >= 0; shift -= 4) code += hex[(id >> shift) & 0xf];
  const ChunkKind* kind = chunk_kind(id);
  return "chunk " + code + (kind ? " (" + std::string(kind->name) + ")" : "");
}

class ThreeDsScan {
 public:
  ThreeDsScan(std::string_view bytes, const std::string& what) : bytes_(bytes), what_(what) {}

  void run() { children(0, 0, bytes_.size(), "the file"); }

 private:
  // The chunks inside [begin, end) of chunk `parent_id`; `parent` names it for messages. Fewer
  // than 6 bytes left over are ignored, as assimp does.
  void children(std::uint16_t parent_id, size_t begin, size_t end, const std::string& parent) {
    for (size_t at = begin; end - at >= chunk_header;) {
      const auto id = static_cast<std::uint16_t>(little_endian(bytes_, at, 2));
      const std::uint32_t length = little_endian(bytes_, at + 2, 4);
      if (length < chunk_header)
        throw corrupt(what_, "3DS " + chunk_name(id) + " at byte " + std::to_string(at) + " has length " +
                                 std::to_string(length) + ", less than its own 6-byte header");
      if (length > end - at)
        throw corrupt(what_, "3DS " + chunk_name(id) + " at byte " + std::to_string(at) + " has length " +
                                 std::to_string(length) + ", but " + parent + " has only " +
                                 std::to_string(end - at) + " bytes left from there");
      const ChunkKind* kind = chunk_kind(id);
      if (kind && parent_id >= kind->parent_first && parent_id <= kind->parent_last)
        chunk(*kind, at, at + chunk_header, at + length);
      at += length;
    }
  }

  void chunk(const ChunkKind& kind, size_t at, size_t body, size_t end) {
    const std::string here = chunk_name(kind.id) + " at byte " + std::to_string(at);
    // The first byte after the name, if the name ends inside the chunk.
    auto after_name = [&]() -> std::optional<size_t> {
      const size_t nul = bytes_.substr(0, end).find('\0', body);
      return nul == std::string_view::npos ? std::nullopt : std::optional<size_t>(nul + 1);
    };
    switch (kind.body) {
      case ChunkBody::children: children(kind.id, body, end, here); return;
      case ChunkBody::name_then_children:
        if (const auto from = after_name()) children(kind.id, *from, end, here);
        return;
      case ChunkBody::counted: counted(here, body, end, kind.count); return;
      case ChunkBody::counted_then_children: {
        const std::uint64_t n = counted(here, body, end, kind.count);
        children(kind.id, body + kind.count.data_at + static_cast<size_t>(n * kind.count.element), end, here);
        return;
      }
      case ChunkBody::name_then_counted:
        if (const auto from = after_name()) counted(here, *from, end, kind.count);
        return;
    }
  }

  // The body [body, end) holds `c`'s count and elements (ChunkCount). Returns the count.
  std::uint64_t counted(const std::string& here, size_t body, size_t end, const ChunkCount& c) const {
    const size_t size = end - body;
    const size_t data_at = c.data_at;
    const std::uint64_t element = c.element;
    if (size < data_at)
      throw corrupt(what_, "3DS " + here + " holds " + std::to_string(size) + " bytes, too few for its " +
                               std::to_string(data_at) + "-byte header");
    const std::uint64_t count = little_endian(bytes_, body + c.count_at, c.width);
    const std::uint64_t needed = times(count, element);
    if (needed > size - data_at)
      throw corrupt(what_, "3DS " + here + " declares " + std::to_string(count) + " " + c.elements + " of at least " +
                               std::to_string(element) + " bytes (" + std::to_string(needed) +
                               " bytes), but holds only " +
                               std::to_string(size - data_at) + " bytes after its count");
    return count;
  }

  std::string_view bytes_;
  const std::string& what_;
};

}  // namespace

void check_collada_before_assimp(std::string_view bytes, const std::string& what) { ColladaScan(bytes, what).run(); }

void check_3ds_before_assimp(std::string_view bytes, const std::string& what) { ThreeDsScan(bytes, what).run(); }

}  // namespace pattern::detail

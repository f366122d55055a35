// The common part of importing: choose the reader, select the group, drop the vertices the
// piece does not use, weld by position where the format calls for it, convert to mm.
#include "pattern/io/import_mesh.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <numeric>
#include <sstream>

#include "io/assimp_precheck.h"
#include "io/fbx_precheck.h"
#include "io/gltf_precheck.h"
#include "io/little_endian.h"
#include "io/import_mesh_internal.h"
#include "io/read_whole_file.h"
#include "pattern/error.h"

namespace pattern {

std::string_view to_string(MeshFormat format) {
  switch (format) {
    case MeshFormat::obj: return "obj";
    case MeshFormat::off: return "off";
    case MeshFormat::ply: return "ply";
    case MeshFormat::stl: return "stl";
    case MeshFormat::gltf: return "gltf";
    case MeshFormat::glb: return "glb";
    case MeshFormat::fbx: return "fbx";
    case MeshFormat::dae: return "dae";
    case MeshFormat::three_ds: return "3ds";
  }
  return "?";
}

std::optional<MeshFormat> format_from_extension(std::string_view extension) {
  if (!extension.empty() && extension.front() == '.') extension.remove_prefix(1);
  std::string lower(extension);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (MeshFormat f : {MeshFormat::obj, MeshFormat::off, MeshFormat::ply, MeshFormat::stl, MeshFormat::gltf,
                       MeshFormat::glb, MeshFormat::fbx, MeshFormat::dae, MeshFormat::three_ds})
    if (lower == to_string(f)) return f;
  return std::nullopt;
}

std::string supported_mesh_extensions() { return "obj, off, ply, stl, gltf, glb, fbx, dae, 3ds"; }

namespace {

bool has_own_reader(MeshFormat format) {
  return format == MeshFormat::obj || format == MeshFormat::off || format == MeshFormat::ply;
}

detail::RawMesh read_own(std::string_view bytes, MeshFormat format, const std::string& what) {
  if (bytes.empty())
    throw Error(ErrorCode::bad_mesh, what + ": the file is empty", "export the mesh again; the file holds no data");
  switch (format) {
    case MeshFormat::obj: return detail::read_obj(bytes, what);
    case MeshFormat::off: return detail::read_off(bytes, what);
    case MeshFormat::ply: return detail::read_ply(bytes, what);
    case MeshFormat::stl:
    case MeshFormat::gltf:
    case MeshFormat::glb:
    case MeshFormat::fbx:
    case MeshFormat::dae:
    case MeshFormat::three_ds: break;
  }
  throw Error(ErrorCode::internal, what + ": no double-precision reader for " + std::string(to_string(format)));
}

std::string name_list(const std::vector<std::string>& names) {
  if (names.empty()) return "the file has no named groups";
  std::string text;
  const size_t shown = std::min<size_t>(names.size(), 40);
  for (size_t i = 0; i < shown; ++i) text += (i ? ", " : "") + ("'" + names[i] + "'");
  if (shown < names.size()) text += ", ... and " + std::to_string(names.size() - shown) + " more";
  return "the file has " + std::to_string(names.size()) + ": " + text;
}

ImportResult assemble(detail::RawMesh raw, MeshFormat format, const ImportOptions& options, const std::string& what) {
  if (!(std::isfinite(options.scale) && options.scale > 0))
    throw Error(ErrorCode::bad_usage, what + ": the unit scale " + std::to_string(options.scale) + " is not a positive number",
                "give the scene's unit as mm, cm, dm or m");
  ImportResult result;
  result.format = format;
  result.reader = raw.reader;
  result.source = what;
  result.groups = raw.names;
  result.file_vertices = static_cast<int>(raw.positions.size());
  result.file_polygons = raw.polygons;
  result.triangulated_polygons = raw.triangulated_polygons;
  result.dropped_primitives = raw.dropped_primitives;

  // Group selection.
  std::vector<std::array<int, 3>> triangles;
  if (options.group) {
    const auto it = std::find(raw.names.begin(), raw.names.end(), *options.group);
    if (it == raw.names.end())
      throw Error(ErrorCode::bad_mesh, what + ": has no group named '" + *options.group + "'; " + name_list(raw.names),
                  "use one of the names above as the piece's \"group\" (pattern info --json lists them too)");
    const int id = static_cast<int>(it - raw.names.begin());
    std::vector<std::uint8_t> label_selected(raw.labels.size(), 0);
    for (size_t l = 0; l < raw.labels.size(); ++l)
      label_selected[l] = std::binary_search(raw.labels[l].begin(), raw.labels[l].end(), id);
    for (size_t t = 0; t < raw.triangles.size(); ++t)
      if (label_selected[raw.triangle_label[t]]) triangles.push_back(raw.triangles[t]);
    result.source = what + "#" + *options.group;
    if (triangles.empty())
      throw Error(ErrorCode::bad_mesh, result.source + ": the group has no faces (only points, lines or nothing)",
                  "choose a group that holds the surface; " + name_list(raw.names));
  } else {
    triangles = std::move(raw.triangles);
  }
  if (triangles.empty())
    throw Error(ErrorCode::bad_mesh,
                what + ": holds no triangles (" + std::to_string(raw.positions.size()) + " vertices, " +
                    std::to_string(raw.polygons) + " faces, " + std::to_string(raw.dropped_primitives) +
                    " of them points or lines)",
                "a piece needs a surface; check that the file is complete and that its extension matches its format");

  const bool weld = options.weld == WeldPolicy::by_position ||
                    (options.weld == WeldPolicy::automatic && !raw.indexed);
  const int n = static_cast<int>(raw.positions.size());

  // Keep only the vertices the selected triangles use, unless the file's own indexing is
  // wanted whole (an indexed file imported without a group keeps its numbering, so that
  // messages and outputs refer to the file's vertex numbers).
  std::vector<int> remap(n, -1);
  const bool compact = options.group.has_value() || weld || !raw.indexed;
  if (compact) {
    for (const auto& t : triangles)
      for (int v : t) remap[v] = 0;
  } else {
    std::fill(remap.begin(), remap.end(), 0);
  }
  std::vector<int> kept;
  for (int v = 0; v < n; ++v)
    if (remap[v] == 0) kept.push_back(v);
  result.unselected_vertices = options.group ? n - static_cast<int>(kept.size()) : 0;

  if (weld) {
    // Exact weld: vertices with equal coordinates (== on doubles, so -0 equals +0) merge into
    // the first of them; new numbers follow the first appearance.
    std::vector<int> order = kept;
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      const Vec3& p = raw.positions[a];
      const Vec3& q = raw.positions[b];
      if (p.x() != q.x()) return p.x() < q.x();
      if (p.y() != q.y()) return p.y() < q.y();
      if (p.z() != q.z()) return p.z() < q.z();
      return a < b;
    });
    std::vector<int> representative(n, -1);
    for (size_t i = 0; i < order.size();) {
      size_t j = i;
      while (j < order.size() && raw.positions[order[j]] == raw.positions[order[i]]) ++j;
      for (size_t k = i; k < j; ++k) representative[order[k]] = order[i];
      i = j;
    }
    int next = 0;
    for (int v : kept)
      if (representative[v] == v) remap[v] = next++;
    for (int v : kept) remap[v] = remap[representative[v]];
    result.welded_vertices = static_cast<int>(kept.size()) - next;
    result.welded_by_position = true;
    result.mesh.positions.resize(next);
    for (int v : kept)
      if (representative[v] == v) result.mesh.positions[remap[v]] = raw.positions[v] * options.scale;
  } else {
    for (size_t i = 0; i < kept.size(); ++i) remap[kept[i]] = static_cast<int>(i);
    result.mesh.positions.reserve(kept.size());
    for (int v : kept) result.mesh.positions.push_back(raw.positions[v] * options.scale);
  }
  for (int v = 0; v < result.mesh.vertex_count(); ++v)
    if (!result.mesh.positions[v].allFinite())
      throw Error(ErrorCode::bad_mesh,
                  result.source + ": vertex " + std::to_string(v) + " overflows to infinity when scaled by " +
                      std::to_string(options.scale) + " to mm",
                  "check the scene's \"units\"; the coordinates are too large");
  result.mesh.triangles.reserve(triangles.size());
  for (const auto& t : triangles) result.mesh.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
  return result;
}

// assimp's message for a cut binary STL is "Failed to determine STL storage representation";
// say what is wrong instead. `head` is the file's first bytes (at least 84 if it has them).
void check_stl(std::string_view head, std::uintmax_t size, const std::string& what) {
  const size_t text_start = head.find_first_not_of(" \t\r\n");
  const bool says_solid = text_start != std::string_view::npos && head.substr(text_start, 5) == "solid";
  if (size >= 84) {
    const std::uint32_t count = detail::little_endian(head, 80, 4);
    const std::uintmax_t expected = 84 + 50 * static_cast<std::uintmax_t>(count);
    if (size >= expected || says_solid) return;  // binary (perhaps padded), or ASCII: assimp decides
    throw Error(ErrorCode::bad_mesh,
                what + ": binary STL header says " + std::to_string(count) + " triangles (" + std::to_string(expected) +
                    " bytes), but the file has " + std::to_string(size) + " bytes (truncated)",
                "the file is truncated or corrupt; export it again");
  }
  if (!says_solid)
    throw Error(ErrorCode::bad_mesh,
                what + ": " + std::to_string(size) + " bytes is too short for a binary STL, and it does not start with 'solid'",
                "the file is truncated or not an STL file; export it again");
}

std::string read_mesh_file(const std::filesystem::path& file) {
  return detail::read_whole_file(file, "a mesh file", ErrorCode::bad_mesh,
                                 "check the path (relative paths start at the scene's folder)",
                                 "name the mesh file itself");
}

// The checks made before assimp reads a file's bytes: COLLADA's, 3DS's, glTF's, GLB's and FBX's
// are in assimp_precheck.h, gltf_precheck.h and fbx_precheck.h.
// assimp 5.2.4's OBJ, OFF and PLY readers are not safe on malformed input (all found by
// fuzz_import with the assimp reader): a binary PLY whose header lacks 'end_header' makes it read
// past its buffer (SEGV), also when a comment mentions end_header; a PLY header with no body makes
// it loop; a mutated OFF file makes it read out of bounds. So with ImportReader::assimp a file of
// a format we read ourselves reaches assimp only after our own reader has imported it whole
// (header, counts, every value and index, at least one triangle), and a PLY header must be
// text. Our reader ends a PLY header only at a line of its own `end_header`, as assimp does, so
// the two agree on where the binary data starts. assimp stays the reader of what it is asked to read.
void check_before_assimp(std::string_view bytes, MeshFormat format, const std::string& what) {
  switch (format) {
    case MeshFormat::dae: return detail::check_collada_before_assimp(bytes, what);
    case MeshFormat::three_ds: return detail::check_3ds_before_assimp(bytes, what);
    case MeshFormat::gltf: return detail::check_gltf_before_assimp(bytes, what);
    case MeshFormat::glb: return detail::check_glb_before_assimp(bytes, what);
    case MeshFormat::stl:  // its size against its count (import_mesh checks a file from its head)
      if (!bytes.empty()) check_stl(bytes.substr(0, 84), bytes.size(), what);
      return;
    case MeshFormat::fbx: return detail::check_fbx_before_assimp(bytes, what);
    case MeshFormat::obj:
    case MeshFormat::off:
    case MeshFormat::ply: break;  // our own reader, below
  }
  const std::string note = " (" + std::string(to_string(format)) + " files are checked by our reader before assimp reads them)";
  try {
    (void)assemble(read_own(bytes, format, what), format, ImportOptions{}, what);
  } catch (const Error& e) {
    throw Error(e.code(), e.message() + note, e.hint());
  }
  if (format != MeshFormat::ply) return;
  // Where our reader ended the header (it just read the file whole, so this cannot throw).
  const size_t header_end = detail::split_ply_header(bytes, what).end_header_at;
  // A header is text; our reader and assimp split lines with other bytes in them into different
  // words, and assimp then trusts counts ours never saw (fuzz_import: a 45 GB allocation). Our
  // reader skips comment lines unread, so they are checked here.
  for (size_t i = 0; i < header_end; ++i) {
    const unsigned char c = static_cast<unsigned char>(bytes[i]);
    if ((c < 0x20 || c > 0x7e) && c != '\t' && c != '\r' && c != '\n')
      throw Error(ErrorCode::bad_mesh,
                  what + ": the PLY header holds the byte " + std::to_string(c) + " at byte " + std::to_string(i) +
                      ", which is not text" + note,
                  "the header is corrupt; export the file again");
  }
}

MeshFormat format_of(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  const auto format = format_from_extension(ext);
  if (!format)
    throw Error(ErrorCode::bad_mesh,
                file.string() + ": unknown mesh extension '" + ext + "'; supported: " + supported_mesh_extensions(),
                "convert the mesh to one of these formats, or rename it if the extension is wrong");
  return *format;
}

}  // namespace

ImportResult import_mesh(const std::filesystem::path& file, const ImportOptions& options) {
  const MeshFormat format = format_of(file);
  const std::string what = file.string();
  if (options.reader == ImportReader::automatic && has_own_reader(format))
    return assemble(read_own(read_mesh_file(file), format, what), format, options, what);
  if (format == MeshFormat::ply || format == MeshFormat::dae || format == MeshFormat::three_ds || format == MeshFormat::fbx) {
    // The bytes that were checked are the bytes assimp reads: the file is read once, and cannot
    // change between the check and the read. None of these needs a side file for its geometry
    // (COLLADA, 3DS and FBX name only textures); the shared samples give the same groups,
    // triangles and positions either way.
    const std::string bytes = read_mesh_file(file);
    check_before_assimp(bytes, format, what);
    return assemble(detail::read_with_assimp_memory(bytes, format, what), format, options, what);
  }
  // OBJ may name .mtl files beside it, and glTF its buffers, so assimp reads them from the path,
  // after the check (glTF's: its JSON, read as assimp will read it).
  if (has_own_reader(format) || format == MeshFormat::gltf) check_before_assimp(read_mesh_file(file), format, what);
  // assimp reads the file itself (glTF needs its side files); check emptiness first for a clear message.
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw Error(ErrorCode::io_failed, what + ": no such file", "check the path (relative paths start at the scene's folder)");
  const std::uintmax_t size = std::filesystem::is_regular_file(file, ec) ? std::filesystem::file_size(file, ec) : 0;
  if (size == 0)
    throw Error(ErrorCode::bad_mesh, what + ": the file is empty", "export the mesh again; the file holds no data");
  // A GLB file's JSON chunk, read from its header on (the file need not be read whole).
  if (format == MeshFormat::glb) detail::check_glb_file_before_assimp(file, what);
  if (format == MeshFormat::stl) {
    std::ifstream in(file, std::ios::binary);
    std::string head(84, '\0');
    in.read(head.data(), 84);
    head.resize(static_cast<size_t>(in.gcount()));
    check_stl(head, size, what);
  }
  return assemble(detail::read_with_assimp_file(what, format, what), format, options, what);
}

ImportResult import_mesh_from_memory(std::string_view bytes, MeshFormat format, const ImportOptions& options,
                                     std::string_view name) {
  const std::string what(name);
  if (options.reader == ImportReader::automatic && has_own_reader(format))
    return assemble(read_own(bytes, format, what), format, options, what);
  check_before_assimp(bytes, format, what);
  return assemble(detail::read_with_assimp_memory(bytes, format, what), format, options, what);
}

}  // namespace pattern

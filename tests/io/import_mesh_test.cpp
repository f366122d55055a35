#include "pattern/io/import_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "pattern/error.h"
#include "pattern/mesh/mesh_info.h"
#include "pattern/units.h"
#include "support/run_tool.h"
#include "support/shared_meshes.h"

namespace pattern {
namespace {

using testing::TempDir;

// An octahedron: closed, genus 0, 6 vertices, 8 outward triangles.
TriangleMesh octahedron(double r = 1.0) {
  TriangleMesh m;
  m.positions = {{r, 0, 0}, {-r, 0, 0}, {0, r, 0}, {0, -r, 0}, {0, 0, r}, {0, 0, -r}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

std::string obj_text(const TriangleMesh& m) {
  std::ostringstream out;
  out.precision(17);
  for (const auto& p : m.positions) out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (const auto& t : m.triangles) out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return out.str();
}

std::string off_text(const TriangleMesh& m) {
  std::ostringstream out;
  out.precision(17);
  out << "OFF\n# a comment\n" << m.vertex_count() << " " << m.face_count() << " 0\n";
  for (const auto& p : m.positions) out << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (const auto& t : m.triangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  return out.str();
}

std::string ply_ascii(const TriangleMesh& m) {
  std::ostringstream out;
  out.precision(17);
  out << "ply\nformat ascii 1.0\nelement vertex " << m.vertex_count()
      << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nelement face " << m.face_count()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : m.positions) out << p.x() << " " << p.y() << " " << p.z() << " 255\n";
  for (const auto& t : m.triangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  return out.str();
}

template <typename T>
void put(std::string& out, T value, bool big_endian) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if (big_endian)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(b, sizeof(T));
}

std::string ply_binary(const TriangleMesh& m, bool big_endian) {
  std::string out = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex " + std::to_string(m.vertex_count()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                    std::to_string(m.face_count()) + "\nproperty list uchar uint vertex_indices\nend_header\n";
  for (const auto& p : m.positions)
    for (int k = 0; k < 3; ++k) put(out, static_cast<float>(p[k]), big_endian);
  for (const auto& t : m.triangles) {
    put(out, static_cast<std::uint8_t>(3), big_endian);
    for (int v : t) put(out, static_cast<std::uint32_t>(v), big_endian);
  }
  return out;
}

std::string stl_ascii(const TriangleMesh& m) {
  std::ostringstream out;
  out.precision(9);
  out << "solid test\n";
  for (const auto& t : m.triangles) {
    out << " facet normal 0 0 0\n  outer loop\n";
    for (int v : t) out << "   vertex " << m.positions[v].x() << " " << m.positions[v].y() << " " << m.positions[v].z() << "\n";
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid test\n";
  return out.str();
}

std::string stl_binary(const TriangleMesh& m) {
  std::string out(80, ' ');
  put(out, static_cast<std::uint32_t>(m.face_count()), false);
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) put(out, 0.0f, false);
    for (int v : t)
      for (int k = 0; k < 3; ++k) put(out, static_cast<float>(m.positions[v][k]), false);
    put(out, static_cast<std::uint16_t>(0), false);
  }
  return out;
}

void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Runs `f`, expecting Error(code) whose message contains every one of `parts`.
template <typename F>
void expect_error(F&& f, ErrorCode code, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no error was raised";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.message();
    for (const auto& part : parts) EXPECT_NE(e.message().find(part), std::string::npos) << "'" << part << "' not in: " << e.message();
    EXPECT_FALSE(e.hint().empty()) << e.message();
  }
}

void expect_octahedron(const ImportResult& r) {
  const MeshInfo info = mesh_info(r.mesh);
  EXPECT_EQ(info.vertices, 6);
  EXPECT_EQ(info.faces, 8);
  EXPECT_TRUE(info.manifold) << info.not_manifold_because;
  ASSERT_TRUE(info.boundary_loops);
  EXPECT_EQ(*info.boundary_loops, 0);
  ASSERT_TRUE(info.genus);
  EXPECT_EQ(*info.genus, 0);
}

TEST(import_mesh, every_own_format_round_trips_the_octahedron_from_memory) {
  const TriangleMesh m = octahedron();
  expect_octahedron(import_mesh_from_memory(obj_text(m), MeshFormat::obj));
  expect_octahedron(import_mesh_from_memory(off_text(m), MeshFormat::off));
  expect_octahedron(import_mesh_from_memory(ply_ascii(m), MeshFormat::ply));
  expect_octahedron(import_mesh_from_memory(ply_binary(m, false), MeshFormat::ply));
  expect_octahedron(import_mesh_from_memory(ply_binary(m, true), MeshFormat::ply));
}

// `ply` with `lines` inserted right after its "format" line.
std::string with_header_lines(std::string ply, const std::string& lines) {
  ply.insert(ply.find('\n', ply.find("format")) + 1, lines);
  return ply;
}

void expect_positions(const ImportResult& r, const TriangleMesh& m) {
  ASSERT_EQ(r.mesh.vertex_count(), m.vertex_count());
  for (int v = 0; v < m.vertex_count(); ++v) EXPECT_EQ(r.mesh.positions[v], m.positions[v]) << "vertex " << v;
  EXPECT_EQ(r.mesh.triangles, m.triangles);
}

// The header ends at a line that is just `end_header`: a comment or obj_info line that mentions
// it is free text (a substring search used to end the header there and lose the elements).
TEST(import_mesh, ply_comment_mentioning_end_header_does_not_end_the_header) {
  const TriangleMesh m = octahedron();
  const std::string lines = "comment end_header is here\nobj_info end_header\n";
  for (const std::string& ply : {ply_ascii(m), ply_binary(m, false), ply_binary(m, true)}) {
    const std::string bytes = with_header_lines(ply, lines);
    ASSERT_LT(bytes.find("end_header"), bytes.find("element"));
    expect_positions(import_mesh_from_memory(bytes, MeshFormat::ply, {}, "commented.ply"), m);
  }
  ImportOptions assimp;
  assimp.reader = ImportReader::assimp;
  expect_octahedron(import_mesh_from_memory(with_header_lines(ply_binary(m, false), lines), MeshFormat::ply, assimp));
}

TEST(import_mesh, ply_end_header_line_may_have_trailing_spaces_and_crlf) {
  const TriangleMesh m = octahedron();
  std::string ply = ply_binary(m, false);
  ply.replace(ply.find("end_header\n"), 11, "end_header \t\r\n");
  for (size_t at = ply.find('\n'); at < ply.find("end_header"); at = ply.find('\n', at + 2)) ply.insert(at, "\r");
  expect_positions(import_mesh_from_memory(ply, MeshFormat::ply, {}, "crlf.ply"), m);
  std::string indented = ply_ascii(m);
  indented.replace(indented.find("end_header\n"), 11, " end_header\n");
  expect_error([&] { import_mesh_from_memory(indented, MeshFormat::ply, {}, "indented.ply"); }, ErrorCode::bad_mesh,
               {"indented.ply, header line 10", "not a line of its own 'end_header'"});
}

// Each vertex carries a list of bytes spelling "\nend_header\n": data, never header. With the real
// `end_header` line gone, the header would end at the first such bytes, after lines of binary data;
// that is refused as a header that is not text, not read as a mesh.
TEST(import_mesh, ply_payload_bytes_spelling_end_header_are_data_not_header) {
  const TriangleMesh m = octahedron();
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(m.vertex_count()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nproperty list uchar uchar note\nelement face " +
                    std::to_string(m.face_count()) + "\nproperty list uchar uint vertex_indices\nend_header\n";
  const std::string note = "\nend_header\n";
  for (const auto& p : m.positions) {
    for (int k = 0; k < 3; ++k) put(ply, static_cast<float>(p[k]), false);
    put(ply, static_cast<std::uint8_t>(note.size()), false);
    ply += note;
  }
  for (const auto& t : m.triangles) {
    put(ply, static_cast<std::uint8_t>(3), false);
    for (int v : t) put(ply, static_cast<std::uint32_t>(v), false);
  }
  expect_positions(import_mesh_from_memory(ply, MeshFormat::ply, {}, "noted.ply"), m);

  std::string lost = ply;
  lost.erase(lost.find("end_header\n"), 11);
  expect_error([&] { import_mesh_from_memory(lost, MeshFormat::ply, {}, "lost.ply"); }, ErrorCode::bad_mesh,
               {"lost.ply, header line 10", "which is not text"});
}

TEST(import_mesh, ply_header_without_end_header_in_its_first_64_kib_is_refused_naming_the_file) {
  const TriangleMesh m = octahedron();
  std::string comments;
  while (comments.size() <= 64 * 1024) comments += "comment a long history of this file\n";
  expect_error([&] { import_mesh_from_memory(with_header_lines(ply_ascii(m), comments), MeshFormat::ply, {}, "long.ply"); },
               ErrorCode::bad_mesh, {"long.ply", "no 'end_header' line in its first 65536 bytes"});
  // Just under the bound still reads.
  comments.resize(comments.rfind('\n', 60 * 1024) + 1);
  expect_positions(import_mesh_from_memory(with_header_lines(ply_ascii(m), comments), MeshFormat::ply), m);
  std::string cut = ply_ascii(m);
  cut.resize(cut.find("end_header"));
  expect_error([&] { import_mesh_from_memory(cut, MeshFormat::ply, {}, "cut.ply"); }, ErrorCode::bad_mesh,
               {"cut.ply", "no 'end_header' line"});
}

TEST(import_mesh, stl_soups_weld_by_exact_position_into_a_closed_mesh) {
  const TriangleMesh m = octahedron();
  for (const std::string& bytes : {stl_ascii(m), stl_binary(m)}) {
    const ImportResult r = import_mesh_from_memory(bytes, MeshFormat::stl);
    EXPECT_TRUE(r.welded_by_position);
    EXPECT_EQ(r.file_vertices, 24);  // one per corner
    EXPECT_EQ(r.welded_vertices, 18);
    expect_octahedron(r);
  }
}

TEST(import_mesh, assimp_reads_obj_off_and_ply_with_the_same_topology) {
  const TriangleMesh m = octahedron();
  ImportOptions options;
  options.reader = ImportReader::assimp;
  expect_octahedron(import_mesh_from_memory(obj_text(m), MeshFormat::obj, options));
  expect_octahedron(import_mesh_from_memory(off_text(m), MeshFormat::off, options));
  expect_octahedron(import_mesh_from_memory(ply_binary(m, false), MeshFormat::ply, options));
}

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    unsigned n = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 2]);
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[n & 63] : '=';
  }
  return out;
}

// A glTF 2.0 file with an embedded buffer: the octahedron with one vertex per corner (as UV
// seams leave it), under a node translated by `dx`.
std::string gltf_octahedron(double dx) {
  const TriangleMesh m = octahedron();
  std::string buffer;
  for (const auto& t : m.triangles)
    for (int v : t)
      for (int k = 0; k < 3; ++k) put(buffer, static_cast<float>(m.positions[v][k]), false);
  for (std::uint16_t i = 0; i < 24; ++i) put(buffer, i, false);
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"name": "octa_node", "mesh": 0, "translation": [)" + std::to_string(dx) + R"(, 0, 0]}],
  "meshes": [{"name": "octa", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "buffers": [{"byteLength": 336, "uri": "data:application/octet-stream;base64,)" + base64(buffer) + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 288}, {"buffer": 0, "byteOffset": 288, "byteLength": 48}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 24, "type": "VEC3", "min": [-1, -1, -1], "max": [1, 1, 1]},
                {"bufferView": 1, "componentType": 5123, "count": 24, "type": "SCALAR"}]})";
}

// A COLLADA file in centimetres, Z up: the numbers stay the file's (the scene's units decide).
std::string dae_octahedron() {
  const TriangleMesh m = octahedron();
  std::ostringstream out;
  out << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="g" name="octa"><mesh>
    <source id="g-pos"><float_array id="g-pos-array" count="18">)";
  for (const auto& p : m.positions) out << p.x() << " " << p.y() << " " << p.z() << " ";
  out << R"(</float_array>
      <technique_common><accessor source="#g-pos-array" count="6" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="g-vtx"><input semantic="POSITION" source="#g-pos"/></vertices>
    <triangles count="8"><input semantic="VERTEX" source="#g-vtx" offset="0"/><p>)";
  for (const auto& t : m.triangles) out << t[0] << " " << t[1] << " " << t[2] << " ";
  out << R"(</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n" name="octa_node"><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
  return out.str();
}

// A 3DS chunk: id, length (header included), body; little-endian.
std::string three_ds_chunk(std::uint16_t id, const std::string& body) {
  std::string out;
  put(out, id, false);
  put(out, static_cast<std::uint32_t>(6 + body.size()), false);
  return out + body;
}

// A minimal 3DS file: main chunk > editor > object "octa" > triangle mesh (vertices, faces);
// `face_chunks` go inside the face list, after the faces.
std::string three_ds_octahedron(const std::string& face_chunks = "") {
  const TriangleMesh m = octahedron();
  const auto chunk = three_ds_chunk;
  std::string vertices;
  put(vertices, static_cast<std::uint16_t>(m.vertex_count()), false);
  for (const auto& p : m.positions)
    for (int k = 0; k < 3; ++k) put(vertices, static_cast<float>(p[k]), false);
  std::string faces;
  put(faces, static_cast<std::uint16_t>(m.face_count()), false);
  for (const auto& t : m.triangles) {
    for (int v : t) put(faces, static_cast<std::uint16_t>(v), false);
    put(faces, static_cast<std::uint16_t>(0), false);
  }
  const std::string mesh = chunk(0x4100, chunk(0x4110, vertices) + chunk(0x4120, faces + face_chunks));
  const std::string object = chunk(0x4000, std::string("octa") + '\0' + mesh);
  std::string version;
  put(version, static_cast<std::uint32_t>(3), false);
  return chunk(0x4D4D, chunk(0x0002, version) + chunk(0x3D3D, object));
}

TEST(import_mesh, three_ds_from_memory_reads_the_octahedron) {
  const ImportResult r = import_mesh_from_memory(three_ds_octahedron(), MeshFormat::three_ds, {}, "octa.3ds");
  expect_octahedron(r);
}

TEST(import_mesh, gltf_corners_weld_into_the_octahedron_and_node_transforms_apply) {
  const ImportResult r = import_mesh_from_memory(gltf_octahedron(10.0), MeshFormat::gltf, {}, "octa.gltf");
  EXPECT_EQ(r.file_vertices, 24);
  expect_octahedron(r);
  const Box3 box = bounding_box(r.mesh);
  EXPECT_EQ(box.min.x(), 9.0);
  EXPECT_EQ(box.max.x(), 11.0);
  EXPECT_EQ(r.groups, (std::vector<std::string>{"octa_node", "octa"}));
  ImportOptions by_mesh_name;
  by_mesh_name.group = "octa";
  expect_octahedron(import_mesh_from_memory(gltf_octahedron(0.0), MeshFormat::gltf, by_mesh_name));
}

TEST(import_mesh, collada_keeps_the_file_numbers_and_axes) {
  const ImportResult r = import_mesh_from_memory(dae_octahedron(), MeshFormat::dae, {}, "octa.dae");
  expect_octahedron(r);
  // Neither assimp's conversion of centimetres to metres nor its Z-up rotation: vertex 4 is
  // still (0, 0, 1).
  bool found = false;
  for (const auto& p : r.mesh.positions) found |= p == Vec3(0, 0, 1);
  EXPECT_TRUE(found);
  ImportOptions cm;
  cm.scale = millimetres_per(LengthUnit::cm);
  EXPECT_DOUBLE_EQ(bounding_box(import_mesh_from_memory(dae_octahedron(), MeshFormat::dae, cm).mesh).max.z(), 10.0);
}

TEST(import_mesh, own_readers_keep_double_precision_where_assimp_rounds_to_float) {
  TriangleMesh m = octahedron();
  m.positions[0].x() = 0.12345678901234567;
  const double exact = m.positions[0].x();
  const ImportResult own = import_mesh_from_memory(obj_text(m), MeshFormat::obj);
  EXPECT_EQ(own.mesh.positions[0].x(), exact);
  EXPECT_EQ(import_mesh_from_memory(off_text(m), MeshFormat::off).mesh.positions[0].x(), exact);
  EXPECT_EQ(import_mesh_from_memory(ply_ascii(m), MeshFormat::ply).mesh.positions[0].x(), exact);
  ImportOptions options;
  options.reader = ImportReader::assimp;
  const ImportResult viaassimp = import_mesh_from_memory(obj_text(m), MeshFormat::obj, options);
  EXPECT_EQ(viaassimp.mesh.positions[0].x(), static_cast<double>(static_cast<float>(exact)));
  EXPECT_NE(viaassimp.mesh.positions[0].x(), exact);
}

TEST(import_mesh, scale_converts_file_units_to_millimetres) {
  ImportOptions options;
  options.scale = millimetres_per(LengthUnit::dm);
  const ImportResult r = import_mesh_from_memory(obj_text(octahedron(0.25)), MeshFormat::obj, options);
  EXPECT_DOUBLE_EQ(r.mesh.positions[0].x(), 25.0);
  EXPECT_DOUBLE_EQ(r.mesh.positions[5].z(), -25.0);
  options.scale = millimetres_per(LengthUnit::m);
  const ImportResult stl = import_mesh_from_memory(stl_binary(octahedron(0.5)), MeshFormat::stl, options);
  const Box3 box = bounding_box(stl.mesh);
  EXPECT_DOUBLE_EQ(box.max.x() - box.min.x(), 1000.0);
  options.scale = -1.0;
  expect_error([&] { import_mesh_from_memory(obj_text(octahedron()), MeshFormat::obj, options); }, ErrorCode::bad_usage,
               {"scale"});
}

// A tube with a UV seam: the OBJ repeats no positions but splits texture coordinates at the
// seam; assimp splits vertices there, our weld must join them again.
std::string seamed_tube_obj(int segments, int rings) {
  std::ostringstream out;
  out.precision(17);
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * M_PI * s / segments;
      out << "v " << std::cos(a) << " " << std::sin(a) << " " << r << "\n";
    }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s <= segments; ++s) out << "vt " << static_cast<double>(s) / segments << " " << r << "\n";
  auto v = [&](int r, int s) { return r * segments + (s % segments) + 1; };
  auto vt = [&](int r, int s) { return r * (segments + 1) + s + 1; };
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s)
      out << "f " << v(r, s) << "/" << vt(r, s) << " " << v(r, s + 1) << "/" << vt(r, s + 1) << " " << v(r + 1, s + 1) << "/"
          << vt(r + 1, s + 1) << " " << v(r + 1, s) << "/" << vt(r + 1, s) << "\n";
  return out.str();
}

TEST(import_mesh, a_uv_seamed_tube_stays_one_annulus_with_either_reader) {
  const std::string text = seamed_tube_obj(12, 4);
  for (ImportReader reader : {ImportReader::automatic, ImportReader::assimp}) {
    ImportOptions options;
    options.reader = reader;
    const ImportResult r = import_mesh_from_memory(text, MeshFormat::obj, options);
    const MeshInfo info = mesh_info(r.mesh);
    EXPECT_EQ(info.vertices, 48);
    EXPECT_EQ(info.faces, 72);
    EXPECT_EQ(info.components, 1);
    ASSERT_TRUE(info.boundary_loops);
    EXPECT_EQ(*info.boundary_loops, 2);
    EXPECT_EQ(r.triangulated_polygons, 36);
  }
}

TEST(import_mesh, the_weld_is_exact_one_ulp_apart_stays_apart) {
  TriangleMesh m;
  const double x = 1.0, next = std::nextafter(1.0, 2.0);
  m.positions = {{0, 0, 0}, {x, 0, 0}, {0, 1, 0}, {next, 0, 0}, {1, 1, 0}};
  m.triangles = {{0, 1, 2}, {3, 4, 2}};
  // Through the OFF reader with by_position: 0 and 3 differ by one ulp and must not merge.
  ImportOptions options;
  options.weld = WeldPolicy::by_position;
  const ImportResult r = import_mesh_from_memory(off_text(m), MeshFormat::off, options);
  EXPECT_EQ(r.mesh.vertex_count(), 5);
  EXPECT_EQ(r.welded_vertices, 0);
  m.positions[3].x() = x;
  const ImportResult welded = import_mesh_from_memory(off_text(m), MeshFormat::off, options);
  EXPECT_EQ(welded.mesh.vertex_count(), 4);
  EXPECT_EQ(welded.welded_vertices, 1);
  // As indexed (the default for OFF) the duplicate stays.
  EXPECT_EQ(import_mesh_from_memory(off_text(m), MeshFormat::off).mesh.vertex_count(), 5);
}

const char* two_group_obj =
    "# two squares sharing an edge, in two groups, plus a line\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 5 5 5\n"
    "g left\nf 1 2 3 4\n"
    "g right\nf -6 -3 -2 -5\n"
    "l 1 7\n";

TEST(import_mesh, obj_groups_select_faces_and_compact_vertices) {
  const ImportResult all = import_mesh_from_memory(two_group_obj, MeshFormat::obj);
  EXPECT_EQ(all.mesh.face_count(), 4);
  EXPECT_EQ(all.mesh.vertex_count(), 7);  // the file's numbering, vertex 7 used only by the line
  EXPECT_EQ(all.dropped_primitives, 1);
  EXPECT_EQ(all.groups, (std::vector<std::string>{"left", "right"}));
  for (ImportReader reader : {ImportReader::automatic, ImportReader::assimp}) {
    ImportOptions options;
    options.reader = reader;
    options.group = "right";
    const ImportResult right = import_mesh_from_memory(two_group_obj, MeshFormat::obj, options);
    EXPECT_EQ(right.mesh.face_count(), 2);
    EXPECT_EQ(right.mesh.vertex_count(), 4);
    EXPECT_EQ(right.source, "<memory>#right");
    const Box3 box = bounding_box(right.mesh);
    EXPECT_EQ(box.min.x(), 1.0);
    EXPECT_EQ(box.max.x(), 2.0);
  }
  ImportOptions options;
  options.group = "middle";
  expect_error([&] { import_mesh_from_memory(two_group_obj, MeshFormat::obj, options); }, ErrorCode::bad_mesh,
               {"no group named 'middle'", "'left'", "'right'"});
}

TEST(import_mesh, broken_inputs_raise_precise_errors) {
  const TriangleMesh m = octahedron();
  for (MeshFormat f : {MeshFormat::obj, MeshFormat::off, MeshFormat::ply, MeshFormat::stl, MeshFormat::glb})
    expect_error([&] { import_mesh_from_memory("", f, {}, "empty." + std::string(to_string(f))); }, ErrorCode::bad_mesh,
                 {"empty"});
  expect_error([] { import_mesh_from_memory("v 0 0 0\nv 1 0 0\nv 0 1 0\n", MeshFormat::obj, {}, "points.obj"); },
               ErrorCode::bad_mesh, {"points.obj", "no triangles"});
  expect_error([] { import_mesh_from_memory("v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", MeshFormat::obj, {}, "nan.obj"); },
               ErrorCode::bad_mesh, {"nan.obj, line 2", "vertex 2", "non-finite"});
  expect_error([] { import_mesh_from_memory("v 0 0 0\nv 1 0 0\nf 1 2 3\n", MeshFormat::obj, {}, "idx.obj"); },
               ErrorCode::bad_mesh, {"idx.obj, line 3", "refers to vertex 3"});
  expect_error([] { import_mesh_from_memory("v 0 0 zero\n", MeshFormat::obj, {}, "word.obj"); }, ErrorCode::bad_mesh,
               {"line 1", "'zero'"});
  expect_error([] { import_mesh_from_memory("OFF\n6 8 0\n1 0 0\n", MeshFormat::off, {}, "cut.off"); },
               ErrorCode::bad_mesh, {"cut.off", "ends after 1 of 6 vertices"});
  const std::string off = off_text(m);
  expect_error([&] { import_mesh_from_memory(off.substr(0, off.size() - 4), MeshFormat::off, {}, "cut2.off"); },
               ErrorCode::bad_mesh, {"cut2.off", "face 7"});
  expect_error([] { import_mesh_from_memory("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", MeshFormat::off, {}, "i.off"); },
               ErrorCode::bad_mesh, {"i.off, line 6", "face 0 refers to vertex 7"});
  const std::string ply = ply_binary(m, false);
  expect_error([&] { import_mesh_from_memory(ply.substr(0, ply.size() - 5), MeshFormat::ply, {}, "cut.ply"); },
               ErrorCode::bad_mesh, {"cut.ply", "ends at byte"});
  // A binary STL cut in the middle of its triangles: assimp's size check reports it.
  const std::string stl = stl_binary(m);
  expect_error([&] { import_mesh_from_memory(stl.substr(0, 84 + 50 * 3 + 20), MeshFormat::stl, {}, "cut.stl"); },
               ErrorCode::bad_mesh, {"cut.stl", "header says 8 triangles (484 bytes)", "has 254 bytes (truncated)"});
  expect_error([&] { import_mesh_from_memory(stl.substr(0, 60), MeshFormat::stl, {}, "short.stl"); }, ErrorCode::bad_mesh,
               {"short.stl", "too short"});
  // Wrong extension: binary STL bytes read as OBJ, OBJ text read as PLY.
  expect_error([&] { import_mesh_from_memory(stl, MeshFormat::obj, {}, "wrong.obj"); }, ErrorCode::bad_mesh,
               {"wrong.obj", "binary data"});
  expect_error([&] { import_mesh_from_memory(obj_text(m), MeshFormat::ply, {}, "wrong.ply"); }, ErrorCode::bad_mesh,
               {"wrong.ply", "not a PLY file"});
  expect_error([&] { import_mesh_from_memory(obj_text(m), MeshFormat::off, {}, "wrong.off"); }, ErrorCode::bad_mesh,
               {"wrong.off", "not 'OFF'"});
}

TEST(import_mesh, files_errors_name_the_file_and_unknown_extensions_list_the_formats) {
  TempDir dir;
  expect_error([&] { import_mesh(dir / "absent.obj"); }, ErrorCode::io_failed, {"absent.obj", "no such file"});
  write_file(dir / "mesh.xyz", "1 2 3\n");
  expect_error([&] { import_mesh(dir / "mesh.xyz"); }, ErrorCode::bad_mesh, {"mesh.xyz", "'.xyz'", "obj, off, ply, stl"});
  write_file(dir / "empty.stl", "");
  expect_error([&] { import_mesh(dir / "empty.stl"); }, ErrorCode::bad_mesh, {"empty.stl", "empty"});
  write_file(dir / "upper.STL", stl_binary(octahedron()));
  expect_octahedron(import_mesh(dir / "upper.STL"));
  write_file(dir / "garbage.fbx", std::string(200, 'x'));
  expect_error([&] { import_mesh(dir / "garbage.fbx"); }, ErrorCode::bad_mesh, {"garbage.fbx", "assimp"});
}

TEST(import_mesh, random_bytes_never_crash_any_reader) {
  std::mt19937 rng(12345);
  const TriangleMesh m = octahedron();
  const std::vector<std::pair<MeshFormat, std::string>> seeds = {
      {MeshFormat::obj, obj_text(m)}, {MeshFormat::off, off_text(m)}, {MeshFormat::ply, ply_binary(m, false)},
      {MeshFormat::ply, ply_ascii(m)}, {MeshFormat::stl, stl_binary(m)}, {MeshFormat::stl, stl_ascii(m)}};
  int errors = 0, imported = 0;
  for (const auto& [format, seed] : seeds)
    for (int trial = 0; trial < 60; ++trial) {
      std::string bytes = seed;
      const int flips = 1 + static_cast<int>(rng() % 8);
      for (int k = 0; k < flips; ++k) bytes[rng() % bytes.size()] = static_cast<char>(rng() % 256);
      if (trial % 3 == 0) bytes.resize(rng() % bytes.size());
      try {
        const ImportResult r = import_mesh_from_memory(bytes, format);
        for (const auto& p : r.mesh.positions) ASSERT_TRUE(p.allFinite());
        for (const auto& t : r.mesh.triangles)
          for (int v : t) ASSERT_TRUE(v >= 0 && v < r.mesh.vertex_count());
        ++imported;
      } catch (const Error& e) {
        EXPECT_FALSE(e.message().empty());
        ++errors;
      }
    }
  EXPECT_GT(errors, 0);
  EXPECT_GT(imported, 0);
}

// --- The shared third-party meshes: counts from ../shared/meshes/SOURCES.md ---------------

struct SharedCase {
  std::string file;
  int vertices, faces, loops, components;
};

class shared_good_mesh : public ::testing::TestWithParam<SharedCase> {};

TEST_P(shared_good_mesh, imports_with_the_vertex_face_loop_and_component_counts_of_sources_md) {
  const SharedCase& c = GetParam();
  PATTERN_SHARED_MESH_OR_SKIP(path, c.file);
  const ImportResult r = import_mesh(path);
  const MeshInfo info = mesh_info(r.mesh);
  EXPECT_EQ(info.referenced_vertices, c.vertices);
  EXPECT_EQ(info.faces, c.faces);
  EXPECT_EQ(info.components, c.components);
  EXPECT_TRUE(info.manifold) << info.not_manifold_because;
  ASSERT_TRUE(info.boundary_loops);
  EXPECT_EQ(*info.boundary_loops, c.loops);
  EXPECT_TRUE(info.problems.empty()) << info.problems.front().message;
}

std::string case_name(const ::testing::TestParamInfo<SharedCase>& info) {
  std::string name = info.param.file;
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(
    sources_md, shared_good_mesh,
    ::testing::Values(SharedCase{"mpfb2/better_socks_low.obj", 488, 936, 2, 2},
                      SharedCase{"mpfb2/makehuman_base_hm08.obj", 19158, 36972, 28, 154},
                      SharedCase{"makehuman-assets/female1605.obj", 1605, 3168, 4, 2},
                      SharedCase{"makehuman-assets/female_generic.obj", 13868, 27732, 0, 1},
                      SharedCase{"makehuman-assets/female_sportsuit01.obj", 1797, 3436, 7, 2},
                      SharedCase{"makehuman-assets/male_casualsuit04.obj", 1696, 3240, 7, 2},
                      SharedCase{"makehuman-assets/proxy741.obj", 741, 1460, 3, 1},
                      SharedCase{"makehuman-assets/skirthelper.obj", 720, 1368, 2, 1},
                      SharedCase{"makehuman-assets/tightshelper.obj", 2674, 5300, 3, 1},
                      SharedCase{"cgal/hand.off", 1197, 2390, 0, 1}, SharedCase{"cgal/head.off", 1487, 2918, 3, 1},
                      SharedCase{"cgal/holes.off", 4291, 8288, 7, 1}, SharedCase{"cgal/man.off", 17495, 34986, 0, 1},
                      SharedCase{"cgal/mask_cone.off", 1230, 2332, 2, 2},
                      SharedCase{"cgal/mushroom.off", 2337, 4608, 1, 1},
                      SharedCase{"cgal/nefertiti.off", 299, 562, 1, 1},
                      SharedCase{"pmp/hemisphere.off", 1861, 3600, 1, 1},
                      SharedCase{"pmp/hole_capsule.off", 89, 152, 3, 1},
                      SharedCase{"pmp/icosahedron_ascii.stl", 12, 20, 0, 1},
                      SharedCase{"pmp/icosahedron_binary.stl", 12, 20, 0, 1},
                      SharedCase{"openlimb/Mean_Skin_Shape.stl", 9650, 19161, 1, 1},
                      SharedCase{"assimp/BoxTextured-glTF/BoxTextured.gltf", 8, 12, 0, 1},
                      SharedCase{"assimp/BoxTextured.glb", 8, 12, 0, 1},
                      SharedCase{"assimp/animation_with_skeleton.fbx", 1058, 2112, 0, 1},
                      SharedCase{"assimp/box.fbx", 8, 12, 0, 1}, SharedCase{"assimp/box_ascii.FBX", 8, 12, 0, 1},
                      SharedCase{"assimp/cube_binary.ply", 8, 12, 0, 1}, SharedCase{"assimp/fels.3ds", 386, 768, 0, 1},
                      SharedCase{"assimp/sphere.dae", 382, 760, 0, 1}, SharedCase{"assimp/test1.3ds", 72, 108, 0, 9}),
    case_name);

TEST(import_mesh, makehuman_body_group_is_closed_genus_zero_with_13380_vertices_in_mm) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "mpfb2/makehuman_base_hm08.obj");
  ImportOptions options;
  options.group = "body";
  options.scale = millimetres_per(LengthUnit::dm);
  const ImportResult r = import_mesh(path, options);
  const MeshInfo info = mesh_info(r.mesh);
  EXPECT_EQ(info.vertices, 13380);
  EXPECT_EQ(info.components, 1);
  ASSERT_TRUE(info.boundary_loops && info.genus);
  EXPECT_EQ(*info.boundary_loops, 0);
  EXPECT_EQ(*info.genus, 0);
  ASSERT_TRUE(info.box);
  const double height = info.box->max.y() - info.box->min.y();
  EXPECT_GT(height, 1600.0);  // ~17 dm tall (SOURCES.md), now in mm
  EXPECT_LT(height, 1750.0);
  EXPECT_EQ(r.source, path.string() + "#body");
  EXPECT_EQ(r.groups.size(), 139u);
}

TEST(import_mesh, makehuman_helper_tights_group_has_three_openings) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "mpfb2/makehuman_base_hm08.obj");
  ImportOptions options;
  options.group = "helper-tights";
  const MeshInfo info = mesh_info(import_mesh(path, options).mesh);
  EXPECT_EQ(info.vertices, 2674);  // the same geometry as makehuman-assets/tightshelper.obj
  EXPECT_EQ(info.faces, 5300);
  ASSERT_TRUE(info.boundary_loops);
  EXPECT_EQ(*info.boundary_loops, 3);
  EXPECT_EQ(info.components, 1);
}

TEST(import_mesh, makehuman_unknown_group_lists_the_groups_there_are) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "mpfb2/makehuman_base_hm08.obj");
  ImportOptions options;
  options.group = "helper-socks";
  expect_error([&] { import_mesh(path, options); }, ErrorCode::bad_mesh,
               {"no group named 'helper-socks'", "the file has 139", "'body'", "'helper-tights'"});
}

TEST(import_mesh, double_and_assimp_readers_agree_on_the_makehuman_body_to_float_precision) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "mpfb2/makehuman_base_hm08.obj");
  ImportOptions own, viaassimp;
  own.group = viaassimp.group = "body";
  viaassimp.reader = ImportReader::assimp;
  const ImportResult a = import_mesh(path, own), b = import_mesh(path, viaassimp);
  ASSERT_EQ(a.mesh.vertex_count(), b.mesh.vertex_count());
  ASSERT_EQ(a.mesh.face_count(), b.mesh.face_count());
  // assimp numbers vertices by face corner, so compare the sorted positions.
  auto sorted = [](std::vector<Vec3> p) {
    std::sort(p.begin(), p.end(), [](const Vec3& x, const Vec3& y) {
      return std::lexicographical_compare(x.data(), x.data() + 3, y.data(), y.data() + 3);
    });
    return p;
  };
  const std::vector<Vec3> pa = sorted(a.mesh.positions), pb = sorted(b.mesh.positions);
  double worst = 0.0;
  for (size_t v = 0; v < pa.size(); ++v) worst = std::max(worst, (pa[v] - pb[v]).norm());
  EXPECT_LT(worst, 1e-6);  // dm-scale coordinates, float32 has ~7 digits
  EXPECT_GT(worst, 0.0);   // but not exactly equal: assimp rounded to float
}

TEST(import_mesh, binary_and_ascii_spider_stl_give_the_same_mesh) {
  PATTERN_SHARED_MESH_OR_SKIP(ascii, "assimp/Spider_ascii.stl");
  PATTERN_SHARED_MESH_OR_SKIP(binary, "assimp/Spider_binary.stl");
  const ImportResult a = import_mesh(ascii), b = import_mesh(binary);
  EXPECT_EQ(a.mesh.vertex_count(), 722);
  EXPECT_EQ(a.mesh.face_count(), 1368);  // 56 of them degenerate: mesh.validate reports or drops them
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
}

TEST(import_mesh, instanced_glb_nodes_are_placed_once_per_instance) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "trimesh/CesiumMilkTruck.glb");
  const ImportResult r = import_mesh(path);
  EXPECT_EQ(r.mesh.vertex_count(), 1840);  // SOURCES.md: 1840 / 3624 after node instancing
  EXPECT_EQ(r.mesh.face_count(), 3624);
  EXPECT_EQ(mesh_info(r.mesh).components, 13);
}

TEST(import_mesh, importing_twice_gives_identical_meshes) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "assimp/spider.fbx");
  const ImportResult a = import_mesh(path), b = import_mesh(path);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  ASSERT_EQ(a.mesh.positions.size(), b.mesh.positions.size());
  for (size_t v = 0; v < a.mesh.positions.size(); ++v) EXPECT_EQ(a.mesh.positions[v], b.mesh.positions[v]);
}

}  // namespace
}  // namespace pattern

// --- The io.import stage, through `pattern run --only` -----------------------------------

namespace pattern {
namespace {

nlohmann::json run_import_only(const std::filesystem::path& scene, const std::filesystem::path& out, int& exit_code,
                               std::string& err) {
  const auto run = testing::run_tool({"run", scene.string(), "--only", "io.import", "--json", "-q", "-o", out.string()});
  exit_code = run.exit_code;
  err = run.err;
  return run.exit_code == 0 ? nlohmann::json::parse(run.out) : nlohmann::json();
}

TEST(io_import_stage, reports_per_piece_import_figures_in_mm) {
  TempDir dir;
  write_file(dir / "a.obj", obj_text(octahedron(2.0)));
  write_file(dir / "b.stl", stl_binary(octahedron(1.0)));
  write_file(dir / "scene.json",
             "{\"units\": \"cm\", \"pieces\": [{\"name\": \"a\", \"mesh\": \"a.obj\"}, {\"name\": \"b\", \"mesh\": \"b.stl\"}]}");
  int code = -1;
  std::string err;
  const nlohmann::json report = run_import_only(dir / "scene.json", dir / "out", code, err);
  ASSERT_EQ(code, 0) << err;
  const nlohmann::json& a = report["pieces"]["a"]["import"];
  EXPECT_EQ(a["vertices"], 6);
  EXPECT_EQ(a["format"], "obj");
  EXPECT_EQ(a["scale_to_mm"], 10.0);
  EXPECT_EQ(a["welded_by_position"], false);
  const nlohmann::json& b = report["pieces"]["b"]["import"];
  EXPECT_EQ(b["vertices"], 6);  // two pieces are welded separately: 6 + 6, never merged
  EXPECT_EQ(b["welded_vertices"], 18);
  EXPECT_EQ(b["welded_by_position"], true);
}

TEST(io_import_stage, an_unreadable_piece_fails_naming_the_piece_and_file) {
  TempDir dir;
  write_file(dir / "bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n");
  write_file(dir / "scene.json", "{\"units\": \"mm\", \"pieces\": [{\"name\": \"sleeve\", \"mesh\": \"bad.off\"}]}");
  int code = -1;
  std::string err;
  run_import_only(dir / "scene.json", dir / "out", code, err);
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("piece 'sleeve'"), std::string::npos) << err;
  EXPECT_NE(err.find("bad.off"), std::string::npos) << err;
  EXPECT_NE(err.find("ends after 2 of 3 vertices"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(io_import_stage, makehuman_group_piece_in_decimetres) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "mpfb2/makehuman_base_hm08.obj");
  TempDir dir;
  write_file(dir / "scene.json", "{\"units\": \"dm\", \"pieces\": [{\"name\": \"tights\", \"mesh\": \"" + path.string() +
                                     "\", \"group\": \"helper-tights\"}]}");
  int code = -1;
  std::string err;
  const nlohmann::json report = run_import_only(dir / "scene.json", dir / "out", code, err);
  ASSERT_EQ(code, 0) << err;
  const nlohmann::json& t = report["pieces"]["tights"]["import"];
  EXPECT_EQ(t["vertices"], 2674);
  EXPECT_EQ(t["source"], path.string() + "#helper-tights");
  EXPECT_EQ(t["unselected_vertices"], 19158 - 2674);
}

// ---- Size checks before assimp reads COLLADA and 3DS (assimp_precheck.h, issue #5) ----------

// `text` with its first `from` replaced by `to` (the test fails if `from` is not there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the generated file";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(import_mesh, collada_float_array_count_of_1e12_is_refused_before_assimp_reserves_it) {
  const std::string dae = replaced(dae_octahedron(), "count=\"18\"", "count=\"1000000000000\"");
  expect_error([&] { import_mesh_from_memory(dae, MeshFormat::dae, {}, "huge.dae"); }, ErrorCode::bad_mesh,
               {"huge.dae: <float_array> at byte ", "count=1000000000000",
                "more values than the file has bytes (" + std::to_string(dae.size()) + ")"});
  // The same through a file (pattern info, pattern run), where assimp reads the path itself.
  TempDir dir;
  write_file(dir / "huge.dae", dae);
  expect_error([&] { import_mesh(dir / "huge.dae"); }, ErrorCode::bad_mesh, {"huge.dae: <float_array>", "count=1000000000000"});
  // pugixml reads counts in hex too, and a clamped or wrapped value must not slip under the bound.
  expect_error([&] { import_mesh_from_memory(replaced(dae_octahedron(), "count=\"18\"", "count=\" 0x7fffffffffffffffff\""),
                                             MeshFormat::dae, {}, "hex.dae"); },
               ErrorCode::bad_mesh, {"hex.dae: <float_array>", "count=18446744073709551615"});
}

TEST(import_mesh, collada_primitive_count_times_index_stride_beyond_the_file_is_refused) {
  // 8 triangles, but an input offset of 1e8 makes assimp reserve 8 x 3 x (1e8 + 1) indices.
  const std::string dae = replaced(dae_octahedron(), "offset=\"0\"", "offset=\"100000000\"");
  expect_error([&] { import_mesh_from_memory(dae, MeshFormat::dae, {}, "stride.dae"); }, ErrorCode::bad_mesh,
               {"stride.dae: <triangles> at byte ", "count=8", "index stride of 100000001", "more indices than the file has bytes"});
  const std::string many = replaced(dae_octahedron(), "<triangles count=\"8\"", "<triangles count=\"4000000000\"");
  expect_error([&] { import_mesh_from_memory(many, MeshFormat::dae, {}, "many.dae"); }, ErrorCode::bad_mesh,
               {"many.dae: <triangles>", "count=4000000000", "index stride of 1"});
}

TEST(import_mesh, collada_index_list_with_a_non_index_byte_is_refused_instead_of_looping) {
  // assimp 5.2.4 never gets past a '$' in <p> and appends zeros until memory runs out (fuzz_import).
  const std::string dae = replaced(dae_octahedron(), "<p>0 ", "<p>0$");
  const size_t dollar = dae.find('$');
  expect_error([&] { import_mesh_from_memory(dae, MeshFormat::dae, {}, "junk.dae"); }, ErrorCode::bad_mesh,
               {"junk.dae: <p> at byte " + std::to_string(dae.find("<p>")), "'$' (byte 36) at byte " + std::to_string(dollar),
                "not part of an index list"});
  // A decimal point is as fatal to assimp's index reader, and a character reference is refused unread.
  expect_error([&] { import_mesh_from_memory(replaced(dae_octahedron(), "<p>0 ", "<p>0.5 "), MeshFormat::dae, {}, "dot.dae"); },
               ErrorCode::bad_mesh, {"dot.dae: <p>", "'.' (byte 46)"});
  expect_error([&] { import_mesh_from_memory(replaced(dae_octahedron(), "<p>0 ", "<p>&#48; "), MeshFormat::dae, {}, "ref.dae"); },
               ErrorCode::bad_mesh, {"ref.dae: <p>", "'&' (byte 38)"});
}

TEST(import_mesh, three_ds_vertex_count_beyond_its_chunk_is_refused) {
  // The generated octahedron's vertex list (chunk 0x4110) starts at byte 39; its uint16 count at 45.
  std::string bytes = three_ds_octahedron();
  ASSERT_EQ(bytes.substr(39, 2), std::string("\x10\x41", 2));
  ASSERT_EQ(static_cast<unsigned char>(bytes[45]), 6u);
  bytes[45] = static_cast<char>(0xe8);  // 1000 vertices (0x03e8) of 12 bytes in a 74-byte body
  bytes[46] = static_cast<char>(0x03);
  expect_error([&] { import_mesh_from_memory(bytes, MeshFormat::three_ds, {}, "count.3ds"); }, ErrorCode::bad_mesh,
               {"count.3ds: 3DS chunk 0x4110 (vertex list) at byte 39", "declares 1000 vertices of at least 12 bytes",
                "holds only 72 bytes after its count"});
  // A vertex list longer than the triangle mesh holding it.
  std::string longer = three_ds_octahedron();
  longer[41] = static_cast<char>(static_cast<unsigned char>(longer[41]) + 100);
  expect_error([&] { import_mesh_from_memory(longer, MeshFormat::three_ds, {}, "long.3ds"); }, ErrorCode::bad_mesh,
               {"long.3ds: 3DS chunk 0x4110 (vertex list) at byte 39 has length 180",
                "but chunk 0x4100 (triangle mesh) at byte 33 has only"});
}

TEST(import_mesh, three_ds_face_material_list_beyond_its_chunk_is_refused_and_one_that_fits_reads) {
  // A material list inside the face list: a NUL-terminated name, then a uint16 count of face indices.
  auto materials = [](std::uint16_t count, int indices) {
    std::string body = std::string("skin") + '\0';
    put(body, count, false);
    for (int k = 0; k < indices; ++k) put(body, static_cast<std::uint16_t>(k), false);
    return three_ds_chunk(0x4130, body);
  };
  expect_error([&] { import_mesh_from_memory(three_ds_octahedron(materials(1000, 2)), MeshFormat::three_ds, {}, "mat.3ds"); },
               ErrorCode::bad_mesh,
               {"mat.3ds: 3DS chunk 0x4130 (face material list)", "declares 1000 face indices of at least 2 bytes",
                "holds only 4 bytes after its count"});
  expect_octahedron(import_mesh_from_memory(three_ds_octahedron(materials(8, 8)), MeshFormat::three_ds, {}, "mat8.3ds"));
}

TEST(import_mesh, three_ds_keyframe_track_of_3e9_keys_is_refused_before_assimp_reserves_73_gb) {
  // The fuzzed file's shape: a position track (0xb020) declaring 3048270272 keys but holding one.
  std::string track(10, '\0');
  put(track, static_cast<std::uint32_t>(3048270272u), false);
  track += std::string(18, '\0');
  std::string node_name = std::string("octa") + '\0' + std::string(4, '\0');
  put(node_name, static_cast<std::uint16_t>(0xffff), false);
  const std::string keyframer =
      three_ds_chunk(0xb000, three_ds_chunk(0xb002, three_ds_chunk(0xb010, node_name) + three_ds_chunk(0xb020, track)));
  std::string bytes = three_ds_octahedron() + keyframer;
  const std::uint32_t main_length = static_cast<std::uint32_t>(bytes.size());
  std::memcpy(&bytes[2], &main_length, 4);  // the main chunk now holds the keyframer too (little-endian host)
  const size_t track_at = bytes.size() - (6 + track.size());
  expect_error([&] { import_mesh_from_memory(bytes, MeshFormat::three_ds, {}, "keys.3ds"); }, ErrorCode::bad_mesh,
               {"keys.3ds: 3DS chunk 0xb020 (position track) at byte " + std::to_string(track_at),
                "declares 3048270272 keys of at least 18 bytes", "holds only 18 bytes after its count"});
  // The same track with its one key declared reads (the check refuses only what cannot fit).
  std::string one = bytes;
  const std::uint32_t keys = 1;
  std::memcpy(&one[track_at + 6 + 10], &keys, 4);
  expect_octahedron(import_mesh_from_memory(one, MeshFormat::three_ds, {}, "one_key.3ds"));
}

TEST(import_mesh, shared_collada_and_3ds_samples_pass_the_size_checks_whole) {
  struct Sample {
    const char* path;
    int vertices;
    int faces;
  };
  for (const Sample s : {Sample{"assimp/sphere.dae", 382, 760}, Sample{"assimp/fels.3ds", 386, 768},
                         Sample{"assimp/test1.3ds", 72, 108}}) {
    PATTERN_SHARED_MESH_OR_SKIP(path, s.path);
    const ImportResult r = import_mesh(path);
    EXPECT_EQ(r.mesh.vertex_count(), s.vertices) << s.path;
    EXPECT_EQ(r.mesh.face_count(), s.faces) << s.path;
  }
}

TEST(import_mesh, collada_accessor_reading_past_its_array_is_refused_not_read_out_of_bounds) {
  // assimp 5.2.4 reads accessor elements without comparing them with the array: an empty array
  // was a SEGV in the tool, a 3-value one gave coordinates read from other memory.
  const std::string empty = replaced(dae_octahedron(), "count=\"18\">", "count=\"0\"><!-- ");
  expect_error([&] { import_mesh_from_memory(replaced(empty, "</float_array>", " --></float_array>"), MeshFormat::dae, {},
                                             "empty.dae"); },
               ErrorCode::bad_mesh,
               {"empty.dae: <accessor> at byte ", "reads 6 elements of 3 values (stride 3, offset 0) from '#g-pos-array'",
                "declares only 0 values"});
  expect_error([&] { import_mesh_from_memory(replaced(dae_octahedron(), "count=\"6\" stride=\"3\"", "count=\"6\" stride=\"3\" offset=\"1\""),
                                             MeshFormat::dae, {}, "offset.dae"); },
               ErrorCode::bad_mesh, {"offset.dae: <accessor>", "offset 1", "declares only 18 values"});
  expect_error([&] { import_mesh_from_memory(replaced(dae_octahedron(), "count=\"6\" stride", "count=\"-6\" stride"),
                                             MeshFormat::dae, {}, "negative.dae"); },
               ErrorCode::bad_mesh, {"negative.dae: <accessor>", "negative count ('-6')"});
}

TEST(import_mesh, assimp_reads_a_file_as_the_format_its_extension_names_or_not_at_all) {
  // A whole binary PLY handed over as glTF: assimp used to fall back to guessing from the content
  // and read it with its PLY reader, which crashed on a mutated one (fuzz_import).
  const std::string ply = ply_binary(octahedron(), false);
  expect_octahedron(import_mesh_from_memory(ply, MeshFormat::ply, {}, "octa.ply"));
  for (MeshFormat f : {MeshFormat::gltf, MeshFormat::glb, MeshFormat::fbx, MeshFormat::dae})
    expect_error([&] { import_mesh_from_memory(ply, f, {}, "ply." + std::string(to_string(f))); }, ErrorCode::bad_mesh,
                 {"ply." + std::string(to_string(f)) + ": assimp cannot read it"});
  // OBJ text named .gltf, through a file as `pattern info` reads it.
  TempDir dir;
  write_file(dir / "obj.gltf", obj_text(octahedron()));
  expect_error([&] { import_mesh(dir / "obj.gltf"); }, ErrorCode::bad_mesh, {"obj.gltf: assimp cannot read it"});
}

// assimp 5.2.4 takes an embedded image's format after the '/' of its MIME type without testing
// that there is one: fuzz_import found BoxTextured.glb with "image?png" reading address 0x1. Its
// data-URI parser trusts char offsets and a leading 0x10, and its JSON parser recurses.
TEST(import_mesh, a_gltf_that_would_crash_assimp_is_refused_before_assimp_reads_it) {
  const auto with_images = [](const std::string& images, const std::string& tail = "") {
    std::string text = gltf_octahedron(0.0);
    text.insert(text.rfind('}'), ", \"images\": " + images);
    return text + tail;
  };
  // A GLB (version 2): header, then the JSON chunk padded to 4 bytes with spaces.
  const auto glb = [](std::string json) {
    while (json.size() % 4) json += ' ';
    std::string out = "glTF";
    put(out, static_cast<std::uint32_t>(2), false);
    put(out, static_cast<std::uint32_t>(20 + json.size()), false);
    put(out, static_cast<std::uint32_t>(json.size()), false);
    out += "JSON" + json;
    return out;
  };
  const auto refused = [](const std::string& bytes, MeshFormat format, std::initializer_list<std::string> parts) {
    SCOPED_TRACE(std::string(to_string(format)) + ": " + bytes.substr(bytes.find("\"images\"")));
    expect_error([&] { import_mesh_from_memory(bytes, format, {}, "bad." + std::string(to_string(format))); },
                 ErrorCode::bad_mesh, parts);
  };
  const std::string bad_type = with_images(R"([{"bufferView": 1, "mimeType": "image?png"}])");
  refused(bad_type, MeshFormat::gltf, {"bad.gltf: the glTF \"mimeType\" at byte", "\"image?png\"", "without a subtype"});
  refused(glb(bad_type), MeshFormat::glb, {"bad.glb: the glTF \"mimeType\""});
  // Every way past a JSON reader that is not assimp's: a duplicated key (assimp keeps the first),
  // an escaped key, a NUL inside the type (assimp copies C strings), text after a NUL (assimp
  // stops there), a byte that is not UTF-8.
  refused(with_images(R"([{"bufferView": 1, "mimeType": "image?png", "mimeType": "image/png"}])"), MeshFormat::gltf,
          {"\"image?png\""});
  refused(with_images(R"([{"bufferView": 1, "mime\u0054ype": "image?png"}])"), MeshFormat::gltf, {"\"image?png\""});
  refused(with_images(R"([{"bufferView": 1, "mimeType": "image\u0000/png"}])"), MeshFormat::gltf, {"image\\x00/png"});
  refused(glb(with_images(R"([{"bufferView": 1, "mimeType": "image?png"}])", std::string("\0{", 2))), MeshFormat::glb,
          {"\"image?png\""});
  refused(with_images(R"([{"name": "caf)" + std::string(1, '\xe9') + R"(", "bufferView": 1, "mimeType": "image?png"}])"),
          MeshFormat::gltf, {"image?png"});
  // Data URIs: a media type without '/', a leading 0x10, data past byte 127.
  refused(with_images(R"([{"uri": "data:image/png;base64,AAAA"}, {"uri": "data:imagepng;base64,AAAA"}])"), MeshFormat::gltf,
          {"the glTF \"uri\"", "\"data:imagepng;base64,AAAA\""});
  refused(with_images(R"([{"uri": "\u0010data:image/png;base64,AAAA"}])"), MeshFormat::gltf, {"starts with the byte 0x10"});
  refused(with_images(R"([{"uri": "data:image/)" + std::string(130, 'p') + R"(;base64,AAAA"}])"), MeshFormat::gltf,
          {"puts its data past byte 127"});
  // Nesting that would overflow assimp's recursive parser.
  refused(with_images("[]", "") .insert(1, ", \"extras\": " + std::string(2000, '[') + std::string(2000, ']')),
          MeshFormat::gltf, {"nests more than 1000 deep"});
  // Through a file, as `pattern run` reads one.
  TempDir dir;
  write_file(dir / "bad.glb", glb(bad_type));
  expect_error([&] { import_mesh(dir / "bad.glb"); }, ErrorCode::bad_mesh, {"bad.glb: the glTF \"mimeType\""});
  // A type with its subtype, and data URIs of the usual form, are read as before.
  expect_octahedron(import_mesh_from_memory(with_images(R"([{"bufferView": 1, "mimeType": "image/png"}])"),
                                            MeshFormat::gltf, {}, "good.gltf"));
}

TEST(import_mesh, the_fuzzers_glb_is_refused_and_its_source_still_imports) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "assimp/BoxTextured.glb");
  std::string bytes = testing::read_file(path);
  const size_t at = bytes.find("image/png");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(import_mesh_from_memory(bytes, MeshFormat::glb, {}, "BoxTextured.glb").mesh.face_count(), 12);
  bytes[at + 5] = '?';
  expect_error([&] { import_mesh_from_memory(bytes, MeshFormat::glb, {}, "BoxTextured.glb"); }, ErrorCode::bad_mesh,
               {"BoxTextured.glb: the glTF \"mimeType\"", "\"image?png\""});
}

TEST(import_mesh, three_ds_chunks_nested_200000_deep_end_in_an_error_not_a_stack_overflow) {
  // Main chunks inside main chunks: assimp reads none of them as meshes, and the size check must
  // not descend where assimp does not (a recursion 200000 deep would overflow the stack).
  constexpr size_t depth = 200000;
  std::string bytes(6 * depth, '\0');
  for (size_t k = 0; k < depth; ++k) {
    const std::uint16_t id = 0x4d4d;
    const auto length = static_cast<std::uint32_t>(6 * (depth - k));
    std::memcpy(&bytes[6 * k], &id, 2);  // little-endian host, as three_ds_chunk assumes too
    std::memcpy(&bytes[6 * k + 2], &length, 4);
  }
  expect_error([&] { import_mesh_from_memory(bytes, MeshFormat::three_ds, {}, "deep.3ds"); }, ErrorCode::bad_mesh,
               {"deep.3ds"});
}

// The octahedron skinned to one joint: every vertex fully weighted to joint 0.
std::string dae_skinned_octahedron(const std::string& weights_count = "6", const std::string& vcount = "1 1 1 1 1 1",
                                   const std::string& v = "0 0 0 0 0 0 0 0 0 0 0 0") {
  const std::string controllers = R"(<library_controllers><controller id="c"><skin source="#g">
    <bind_shape_matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</bind_shape_matrix>
    <source id="c-joints"><Name_array id="c-joints-array" count="1">J</Name_array>
      <technique_common><accessor source="#c-joints-array" count="1" stride="1"><param name="JOINT" type="name"/></accessor></technique_common></source>
    <source id="c-bind"><float_array id="c-bind-array" count="16">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</float_array>
      <technique_common><accessor source="#c-bind-array" count="1" stride="16"><param name="TRANSFORM" type="float4x4"/></accessor></technique_common></source>
    <source id="c-w"><float_array id="c-w-array" count="1">1</float_array>
      <technique_common><accessor source="#c-w-array" count="1" stride="1"><param name="WEIGHT" type="float"/></accessor></technique_common></source>
    <joints><input semantic="JOINT" source="#c-joints"/><input semantic="INV_BIND_MATRIX" source="#c-bind"/></joints>
    <vertex_weights count=")" + weights_count + R"("><input semantic="JOINT" source="#c-joints" offset="0"/><input semantic="WEIGHT" source="#c-w" offset="1"/>
      <vcount>)" + vcount + "</vcount><v>" + v + R"(</v></vertex_weights>
  </skin></controller></library_controllers>
  <library_visual_scenes>)";
  const std::string dae = replaced(dae_octahedron(), "<library_visual_scenes>", controllers);
  return replaced(dae, R"(<node id="n" name="octa_node"><instance_geometry url="#g"/></node>)",
                  R"(<node id="J" sid="J" name="J" type="JOINT"/><node id="n" name="octa_node"><instance_controller url="#c"><skeleton>#J</skeleton></instance_controller></node>)");
}

TEST(import_mesh, collada_skin_weights_past_their_joints_weights_or_vertices_are_refused) {
  // Each shape crashed the Release tool inside assimp 5.2.4's loader: SEGV, assertion abort, SEGV.
  expect_octahedron(import_mesh_from_memory(dae_skinned_octahedron(), MeshFormat::dae, {}, "skin.dae"));
  expect_error([] { import_mesh_from_memory(dae_skinned_octahedron("6", "1 1 1 1 1 1", "900000000 0 0 0 0 0 0 0 0 0 0 0"),
                                            MeshFormat::dae, {}, "joint.dae"); },
               ErrorCode::bad_mesh, {"joint.dae: <vertex_weights> at byte ", "names joint 900000000, but '#c-joints' has 1"});
  expect_error([] { import_mesh_from_memory(dae_skinned_octahedron("6", "1 1 1 1 1 1", "0 900000000 0 0 0 0 0 0 0 0 0 0"),
                                            MeshFormat::dae, {}, "weight.dae"); },
               ErrorCode::bad_mesh, {"weight.dae: <vertex_weights>", "names weight 900000000, but '#c-w' has 1"});
  expect_error([] { import_mesh_from_memory(dae_skinned_octahedron("1", "1", "0 0"), MeshFormat::dae, {}, "few.dae"); },
               ErrorCode::bad_mesh, {"few.dae: <vertex_weights>", "count=1, but its mesh '#g' has 6 vertices"});
}

// A binary FBX of nested records, each a name, its properties (already encoded) and its
// children; a zero record ends the file unless `footer` is false. From version 7500 its record
// offsets and counts take 8 bytes and its sentinels 25.
struct FbxRecord {
  std::string name;
  std::string properties;
  int property_count = 0;
  std::vector<FbxRecord> children;
};

void append_u32(std::string& out, std::uint32_t v) { put(out, v, false); }

// A compressed array property: type code, count, encoding 1 (zlib), and `compressed` bytes.
std::string fbx_compressed_array(char type, std::uint32_t count, const std::string& compressed) {
  std::string out(1, type);
  append_u32(out, count);
  append_u32(out, 1);
  append_u32(out, static_cast<std::uint32_t>(compressed.size()));
  return out + compressed;
}

void append_fbx_record(std::string& out, const FbxRecord& r, bool wide) {
  const size_t word = wide ? 8 : 4, start = out.size();
  out += std::string(3 * word, '\0');  // the end offset, the property count and length, set below
  out += static_cast<char>(r.name.size());
  out += r.name;
  out += r.properties;
  for (const FbxRecord& c : r.children) append_fbx_record(out, c, wide);
  if (!r.children.empty()) out += std::string(3 * word + 1, '\0');
  std::string head;
  for (const std::uint64_t v : {std::uint64_t{out.size()}, std::uint64_t(r.property_count), std::uint64_t{r.properties.size()}})
    wide ? put(head, v, false) : put(head, static_cast<std::uint32_t>(v), false);
  out.replace(start, 3 * word, head);
}

std::string fbx_binary(const std::vector<FbxRecord>& records, bool footer = true, std::uint32_t version = 7400) {
  std::string out = std::string("Kaydara FBX Binary  ") + '\0' + '\x1a' + '\0';
  append_u32(out, version);
  const bool wide = version >= 7500;
  for (const FbxRecord& r : records) append_fbx_record(out, r, wide);
  return footer ? out + std::string(wide ? 25 : 13, '\0') : out;
}

FbxRecord fbx_objects_with_vertices(std::uint32_t count, const std::string& compressed) {
  const FbxRecord vertices{"Vertices", fbx_compressed_array('d', count, compressed), 1, {}};
  return FbxRecord{"Objects", "", 0, {FbxRecord{"Geometry", "", 0, {vertices}}}};
}

// assimp 5.2.4 sizes a compressed array's buffer from its declared count and zeroes it before
// inflating: fuzz_import's mutated spider.fbx (123 KB) took `pattern info` to 24 GB.
TEST(import_mesh, fbx_array_declaring_more_than_deflate_can_hold_is_refused_before_assimp) {
  const std::string sixteen(16, 'x');
  expect_error([&] { import_mesh_from_memory(fbx_binary({fbx_objects_with_vertices(1'000'000'000, sixteen)}), MeshFormat::fbx, {}, "bomb.fbx"); },
               ErrorCode::bad_mesh,
               {"bomb.fbx: the FBX array at byte ", "(in 'Vertices' at byte ", "declares 1000000000 values (8000000000 bytes) in 16"});
  // 16 compressed bytes can give 16,512 (2,064 doubles): the check leaves that to assimp, which
  // refuses the file in its own words (it has no FBXHeaderExtension); 2,065 are refused.
  expect_error([&] { import_mesh_from_memory(fbx_binary({fbx_objects_with_vertices(2064, sixteen)}), MeshFormat::fbx, {}, "small.fbx"); },
               ErrorCode::bad_mesh, {"small.fbx: assimp cannot read it"});
  expect_error([&] { import_mesh_from_memory(fbx_binary({fbx_objects_with_vertices(2065, sixteen)}), MeshFormat::fbx, {}, "over.fbx"); },
               ErrorCode::bad_mesh, {"over.fbx: the FBX array", "declares 2065 values (16520 bytes) in 16"});
  // From version 7500, with 8-byte record offsets, the same.
  expect_error([&] { import_mesh_from_memory(fbx_binary({fbx_objects_with_vertices(2065, sixteen)}, true, 7500), MeshFormat::fbx, {}, "wide.fbx"); },
               ErrorCode::bad_mesh, {"wide.fbx: the FBX array", "declares 2065 values (16520 bytes) in 16"});
  expect_error([&] { import_mesh_from_memory(fbx_binary({fbx_objects_with_vertices(2064, sixteen)}, true, 7500), MeshFormat::fbx, {}, "wide.fbx"); },
               ErrorCode::bad_mesh, {"wide.fbx: assimp cannot read it"});
  // assimp tokenizes the file and a NUL it appends: a last record may end on that NUL (a file
  // without its footer and its last byte), and a bomb there is found too (a review's case).
  std::string cut = fbx_binary({fbx_objects_with_vertices(1'000'000'000, sixteen)}, false);
  cut.pop_back();
  expect_error([&] { import_mesh_from_memory(cut, MeshFormat::fbx, {}, "cut.fbx"); }, ErrorCode::bad_mesh,
               {"cut.fbx: the FBX array", "declares 1000000000 values"});
}

// Within deflate's ratio a file can still declare gigabytes: 100 KB at 1032 to 1 is 103 MB.
TEST(import_mesh, fbx_arrays_declaring_more_than_64_times_the_file_are_refused) {
  const std::string compressed(100'000, 'x');
  const std::uint32_t at_the_ratio = 1032 * 100'000 / 8;
  expect_error([&] { import_mesh_from_memory(fbx_binary({fbx_objects_with_vertices(at_the_ratio, compressed)}), MeshFormat::fbx, {}, "zip.fbx"); },
               ErrorCode::bad_mesh,
               {"zip.fbx: the FBX array", "declares 12900000 values (103200000 bytes), which brings its compressed arrays to "
                                          "103200000 bytes, more than 64 MiB plus 64 times the file's"});
  // A tenth of that is within 64 MiB, and left to assimp.
  expect_error([&] { import_mesh_from_memory(fbx_binary({fbx_objects_with_vertices(at_the_ratio / 10, compressed)}), MeshFormat::fbx, {}, "tenth.fbx"); },
               ErrorCode::bad_mesh, {"tenth.fbx: assimp cannot read it"});
}

TEST(import_mesh, fbx_records_nested_over_a_thousand_deep_are_refused) {
  FbxRecord deep{"Leaf", "", 0, {}};
  for (int i = 0; i < 1000; ++i) deep = FbxRecord{"Level", "", 0, {deep}};
  expect_error([&] { import_mesh_from_memory(fbx_binary({deep}), MeshFormat::fbx, {}, "deep.fbx"); }, ErrorCode::bad_mesh,
               {"deep.fbx: its FBX records nest more than 1000 deep at byte ", "('Level')"});
  // 1000 deep is not refused by the check: assimp refuses it in its own words.
  expect_error([&] { import_mesh_from_memory(fbx_binary({deep.children[0]}), MeshFormat::fbx, {}, "deep.fbx"); },
               ErrorCode::bad_mesh, {"deep.fbx: assimp cannot read it"});
}

// The fuzzer's file was spider.fbx with PolygonVertexIndex declaring 973,078,822 values in
// 422 compressed bytes; here spider.fbx's own first index array declares one value more than
// its 192 compressed bytes can give: without the check assimp reads that file without a word
// (722 vertices, 1368 faces, as the source), so this fails cleanly where the check is gone.
TEST(import_mesh, spider_fbx_with_an_index_array_declaring_too_much_is_refused_and_its_source_still_imports) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "assimp/spider.fbx");
  std::string bytes = testing::read_file(path);
  // Its first PolygonVertexIndex: 'i', 126 values, encoding 1, 192 bytes.
  const size_t at = bytes.find(std::string("PolygonVertexIndex") + 'i');
  ASSERT_NE(at, std::string::npos);
  const size_t count_at = at + 19;
  ASSERT_EQ(std::memcmp(bytes.data() + count_at, "\x7e\0\0\0\x01\0\0\0\xc0\0\0\0", 12), 0);
  TempDir dir;
  const ImportResult whole = import_mesh(path, {});
  EXPECT_EQ(whole.mesh.vertex_count(), 722);
  EXPECT_EQ(whole.mesh.face_count(), 1368);
  const std::uint32_t over = 1032 * 192 / 4 + 1;  // 49,537
  std::string count;
  append_u32(count, over);
  bytes.replace(count_at, 4, count);
  write_file(dir / "mutated.fbx", bytes);
  expect_error([&] { import_mesh(dir / "mutated.fbx", {}); }, ErrorCode::bad_mesh,
               {"mutated.fbx: the FBX array at byte " + std::to_string(at + 18), "(in 'PolygonVertexIndex' at byte ",
                "declares 49537 values (198148 bytes) in 192 compressed bytes"});
}

// assimp 5.2.4 builds the bones of a skinned FBX mesh by name: with two bones of one name it
// freed a node twice when the scene was deleted, an abort in the Release tool (fuzz_import).
// Skin weights are not read, so the file imports, with the mesh of its source.
TEST(import_mesh, fbx_with_two_bones_of_one_name_imports_instead_of_aborting) {
  PATTERN_SHARED_MESH_OR_SKIP(path, "assimp/animation_with_skeleton.fbx");
  std::string bytes = testing::read_file(path);
  const std::string name = std::string("Bone.010") + '\0' + '\x01' + "Model";
  const size_t at = bytes.find(name);
  ASSERT_NE(at, std::string::npos);
  ASSERT_NE(bytes.find(std::string("Bone.011") + '\0' + '\x01' + "Model"), std::string::npos);
  const ImportResult source = import_mesh_from_memory(bytes, MeshFormat::fbx, {}, "skeleton.fbx");
  bytes[at + 7] = '1';
  const ImportResult renamed = import_mesh_from_memory(bytes, MeshFormat::fbx, {}, "renamed.fbx");
  EXPECT_EQ(renamed.mesh.vertex_count(), 1058);
  EXPECT_EQ(renamed.mesh.face_count(), 2112);
  EXPECT_EQ(renamed.mesh.triangles, source.mesh.triangles);
  EXPECT_EQ(renamed.mesh.positions, source.mesh.positions);
}

}  // namespace
}  // namespace pattern

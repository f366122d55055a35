// libFuzzer target: mesh import from memory, then validation and topology. The first byte picks
// the format (unless PATTERN_FUZZ_FORMAT names one, below) and the reader, the rest is the file. Any input must import or end in a
// pattern::Error; every imported coordinate must be finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string_view>

#include "pattern/error.h"
#include "pattern/io/import_mesh.h"
#include "pattern/mesh/validate.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  constexpr pattern::MeshFormat formats[] = {pattern::MeshFormat::obj,  pattern::MeshFormat::off, pattern::MeshFormat::ply,
                                             pattern::MeshFormat::stl,  pattern::MeshFormat::gltf, pattern::MeshFormat::glb,
                                             pattern::MeshFormat::fbx,  pattern::MeshFormat::dae, pattern::MeshFormat::three_ds};
  // PATTERN_FUZZ_OWN_READERS=1: only OBJ, OFF and PLY, which our own parsers read. The CI pass
  // fuzzes all nine since the size checks made before assimp reads COLLADA and 3DS
  // (io/assimp_precheck.h) stopped its multi-GB allocations (docs/robustness.md).
  static const bool own_readers = std::getenv("PATTERN_FUZZ_OWN_READERS") != nullptr;
  // PATTERN_FUZZ_FORMAT=fbx (any of the nine extensions; it takes precedence over
  // PATTERN_FUZZ_OWN_READERS): every input is read as that format,
  // for a campaign aimed at one reader; the first byte still picks the reader.
  static const std::optional<pattern::MeshFormat> forced = [] {
    const char* name = std::getenv("PATTERN_FUZZ_FORMAT");
    if (!name) return std::optional<pattern::MeshFormat>();
    const auto format = pattern::format_from_extension(name);
    if (!format) {
      std::fprintf(stderr, "fuzz_import: PATTERN_FUZZ_FORMAT=%s is not one of %s\n", name,
                   pattern::supported_mesh_extensions().c_str());
      std::abort();
    }
    return format;
  }();
  const pattern::MeshFormat format = forced ? *forced : own_readers ? formats[data[0] % 3] : formats[data[0] % 9];
  pattern::ImportOptions options;
  // Odd values of data[0] / 9 ask for assimp as the reader (`pattern info --reader assimp`). For
  // OBJ, OFF and PLY the importer lets assimp see a file only after our reader imported it,
  // because assimp 5.2.4 crashes and hangs on malformed ones (docs/robustness.md); that guard is
  // what this fuzzes in the CI pass.
  options.reader = (data[0] / 9) % 2 == 1 ? pattern::ImportReader::assimp : pattern::ImportReader::automatic;
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const pattern::ImportResult result = pattern::import_mesh_from_memory(bytes, format, options, "fuzz");
    for (const auto& p : result.mesh.positions)
      if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) __builtin_trap();
    pattern::ValidateOptions validate;
    validate.repairs = {pattern::MeshRepair::drop_degenerate, pattern::MeshRepair::drop_unreferenced};
    validate.expect_single_component = false;
    pattern::validate_mesh(result.mesh, validate, "fuzz");
  } catch (const pattern::Error& e) {
    if (e.message().empty()) __builtin_trap();
  }
  return 0;
}

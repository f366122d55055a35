// libFuzzer target: the whole `pattern run` on tiny random meshes and scenes. The input is
// decoded into a mesh of at most 24 vertices and 40 triangles (coordinates on a coarse grid, so
// coincidences and degeneracies are common), one or two pieces, a seam mode, anchors and a
// solver mode; the run must end in a committed output folder or a pattern::Error, with no
// staging folder left behind and no NaN in report.json.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "pattern/error.h"
#include "pattern/io/scene.h"
#include "pattern/pipeline/pipeline.h"

namespace {

namespace fs = std::filesystem;

struct Bytes {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  std::uint8_t next() { return at < size ? data[at++] : 0; }
  bool done() const { return at >= size; }
};

const fs::path& work_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("pattern_fuzz_run_" + std::to_string(getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string mesh_text(Bytes& in) {
  const int vertices = 3 + in.next() % 22;
  const int faces = 1 + in.next() % 40;
  const double scale = 1.0 + in.next() % 50;
  std::ostringstream obj;
  for (int v = 0; v < vertices; ++v)
    obj << "v " << (static_cast<int>(in.next()) - 128) / 16.0 * scale << " " << (static_cast<int>(in.next()) - 128) / 16.0 * scale
        << " " << (static_cast<int>(in.next()) - 128) / 16.0 * scale << "\n";
  for (int f = 0; f < faces && !in.done(); ++f)
    obj << "f " << 1 + in.next() % vertices << " " << 1 + in.next() % vertices << " " << 1 + in.next() % vertices << "\n";
  return obj.str();
}

// Every number in the report is finite (nlohmann would write NaN as null, hiding it).
bool all_finite(const nlohmann::json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured())
    for (const auto& item : j)
      if (!all_finite(item)) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in{data, size};
  const std::uint8_t flags = in.next();
  const int pieces = 1 + (flags & 1);
  nlohmann::json scene = {{"units", "mm"}, {"pieces", nlohmann::json::array()}};
  for (int p = 0; p < pieces; ++p) {
    const fs::path mesh = work_dir() / ("piece" + std::to_string(p) + ".obj");
    std::ofstream(mesh) << mesh_text(in);
    scene["pieces"].push_back({{"name", "piece" + std::to_string(p)}, {"mesh", mesh.string()},
                               {"repair", (flags & 2) ? nlohmann::json::array({"drop_degenerate", "drop_unreferenced", "orient"})
                                                      : nlohmann::json::array()}});
  }
  scene["seams"] = (flags & 4) ? "auto" : "none";
  const int anchors = (flags >> 3) & 3;
  scene["anchors"] = nlohmann::json::array();
  for (int a = 0; a < anchors; ++a) {
    nlohmann::json anchor = {{"point", {(static_cast<int>(in.next()) - 128) / 4.0, (static_cast<int>(in.next()) - 128) / 4.0,
                                        (static_cast<int>(in.next()) - 128) / 4.0}}};
    if (in.next() % 2) anchor["pressure"] = in.next() * 2.0;
    else anchor["strain"] = in.next() / 256.0;
    scene["anchors"].push_back(anchor);
  }
  scene["anchoring"] = {{"max_distance", 1e6}};
  scene["solver"] = {{"mode", (flags & 32) ? "paper" : "default"}, {"max_iterations", 20}};
  if (flags & 64) scene["baselines"] = {"lscm", "shrink"};
  const fs::path out = work_dir() / "out";
  try {
    const pattern::Scene parsed = pattern::parse_scene(scene, work_dir());
    pattern::RunOptions options;
    options.output = out;
    const pattern::RunResult result = pattern::run_scene(pattern::builtin_registry(), parsed, options);
    if (!all_finite(result.report.to_json())) __builtin_trap();
    if (!fs::is_regular_file(result.output / "report.json")) __builtin_trap();
  } catch (const pattern::Error& e) {
    if (e.message().empty()) __builtin_trap();
  }
  // A staging folder must never outlive the run.
  for (const auto& entry : fs::directory_iterator(work_dir()))
    if (entry.path().filename().string().find(".tmp-") != std::string::npos) __builtin_trap();
  return 0;
}

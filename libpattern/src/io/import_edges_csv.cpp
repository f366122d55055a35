#include "pattern/io/import_edges_csv.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string_view>

#include "pattern/error.h"
#include "pattern/io/output_dir.h"
#include "pattern/mesh/geometry.h"
#include "io/parse_number.h"
#include "io/read_whole_file.h"

namespace pattern {
namespace {

constexpr std::string_view header = "v0,v1,length,rest_length,strain,kind";

std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> out;
  size_t start = 0;
  for (size_t i = 0; i <= line.size(); ++i)
    if (i == line.size() || line[i] == ',') {
      out.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  return out;
}

}  // namespace

EdgesCsvStrains read_edges_csv_strains(const std::filesystem::path& file, const TriangleMesh& mesh,
                                       const Topology& topo) {
  const std::string text = detail::read_whole_file(
      file, "an edges.csv file", ErrorCode::bad_scene,
      "start_from names an earlier run's output folder, which has <piece>/edges.csv",
      "start_from names an earlier run's output folder, whose <piece>/edges.csv must be a file");
  const auto bad = [&](int line, const std::string& what) {
    return Error(ErrorCode::bad_scene, file.string() + ", line " + std::to_string(line) + ": " + what,
                 "start_from reads the edges.csv that io.export wrote; run that scene again to write it anew");
  };
  struct Row {
    int v0 = 0, v1 = 0;
    double length = 0, rest_length = 0, strain = 0;
  };
  std::vector<Row> rows;
  std::string_view rest(text);
  int line_number = 0;
  while (!rest.empty()) {
    const size_t end = rest.find('\n');
    std::string_view line = rest.substr(0, end);
    rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line_number == 1) {
      if (line != header)
        throw bad(1, "the header is '" + std::string(line.substr(0, 40)) + "', not '" + std::string(header) + "'");
      continue;
    }
    if (line.empty()) continue;
    const std::vector<std::string_view> cells = split_commas(line);
    if (cells.size() != 6) throw bad(line_number, std::to_string(cells.size()) + " columns, not 6");
    Row row;
    if (!detail::parse_number(cells[0], row.v0) || !detail::parse_number(cells[1], row.v1))
      throw bad(line_number, "the vertex ids '" + std::string(cells[0].substr(0, 20)) + "', '" +
                                 std::string(cells[1].substr(0, 20)) + "' are not vertex numbers");
    const auto number = [&](int column, const char* name, double& value) {
      if (!detail::parse_number(cells[column], value) || !std::isfinite(value))
        throw bad(line_number, std::string("the ") + name + " '" + std::string(cells[column].substr(0, 30)) +
                                   "' is not a finite number");
    };
    number(2, "length", row.length);
    number(3, "rest length", row.rest_length);
    number(4, "strain", row.strain);
    rows.push_back(row);
  }
  if (line_number == 0) throw bad(1, "the file is empty");

  EdgesCsvStrains out;
  const std::vector<double> lengths = edge_lengths(mesh, topo);
  const auto same_length = [&](const Row& row, int e) { return std::abs(row.length - lengths[e]) <= 1e-9 * lengths[e]; };
  const int row_count = static_cast<int>(rows.size());
  const std::string counts =
      file.string() + " has " + std::to_string(row_count) + " edges, the piece " + std::to_string(topo.edge_count());
  if (row_count > topo.edge_count()) {
    // A piece that took a split's small part (flatten.merge_small_parts) kept its vertex
    // numbers, so the earlier run's joined mesh has every edge of this piece under the same
    // vertex pair: those rows are its start.
    std::map<std::array<int, 2>, int> row_of;
    for (size_t r = 0; r < rows.size(); ++r)
      if (!row_of.emplace(std::array<int, 2>{rows[r].v0, rows[r].v1}, static_cast<int>(r)).second) {
        out.mismatch = counts + ", and lists vertices " + std::to_string(rows[r].v0) + " and " + std::to_string(rows[r].v1) +
                       " twice";
        return out;
      }
    std::vector<Row> matched;
    matched.reserve(topo.edges.size());
    for (int e = 0; e < topo.edge_count(); ++e) {
      const auto it = row_of.find(topo.edges[e]);
      if (it == row_of.end() || !same_length(rows[it->second], e)) {
        out.mismatch = counts + ", and not edge " + std::to_string(e) + " (vertices " + std::to_string(topo.edges[e][0]) +
                       " and " + std::to_string(topo.edges[e][1]) + ", " + full_precision(lengths[e]) + " mm) among them";
        return out;
      }
      matched.push_back(rows[it->second]);
    }
    rows = std::move(matched);
  } else if (row_count != topo.edge_count()) {
    out.mismatch = counts;
    return out;
  }
  for (int e = 0; e < topo.edge_count(); ++e) {
    const Row& row = rows[e];
    if (row.v0 != topo.edges[e][0] || row.v1 != topo.edges[e][1]) {
      out.mismatch = file.string() + ": edge " + std::to_string(e) + " joins vertices " + std::to_string(row.v0) +
                     " and " + std::to_string(row.v1) + ", the piece's " + std::to_string(topo.edges[e][0]) + " and " +
                     std::to_string(topo.edges[e][1]);
      return out;
    }
    if (!same_length(row, e)) {
      out.mismatch = file.string() + ": edge " + std::to_string(e) + " is " + full_precision(row.length) +
                     " mm long, the piece's " + full_precision(lengths[e]) + " mm";
      return out;
    }
  }
  // A run that skipped the solver writes its 3D lengths as rest lengths and zero strains: no
  // start, and a worse one than the uniform strain.
  if (std::all_of(rows.begin(), rows.end(), [](const Row& r) { return r.strain == 0 && r.rest_length == r.length; })) {
    out.mismatch = file.string() + " holds the 3D lengths of a run that did not solve the piece (every strain 0)";
    return out;
  }
  out.strains.reserve(rows.size());
  for (const Row& row : rows) out.strains.push_back(row.strain);
  return out;
}

}  // namespace pattern

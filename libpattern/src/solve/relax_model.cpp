#include "pattern/solve/relax_model.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <Eigen/Eigenvalues>

#include "pattern/error.h"
#include "pattern/mesh/geometry.h"
#include "pattern/solve/pressure.h"
#include "pattern/solve/pressure_regions.h"

namespace pattern {
namespace {

// Which side (0, 1 or 2) a triangle row puts on the right of a + b >= (1 + margin) c: the
// longest rest length, the first of equal ones.
int longest_side(double l0, double l1, double l2) {
  const double l[3] = {l0, l1, l2};
  int longest = 0;
  for (int k = 1; k < 3; ++k)
    if (l[k] > l[longest]) longest = k;
  return longest;
}

constexpr double two_pi = 2.0 * std::numbers::pi;

// Sorts by bar and merges repeated bars.
std::vector<std::pair<int, double>> merged(std::vector<std::pair<int, double>> c) {
  std::sort(c.begin(), c.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::pair<int, double>> out;
  for (const auto& [bar, value] : c) {
    if (!out.empty() && out.back().first == bar)
      out.back().second += value;
    else
      out.emplace_back(bar, value);
  }
  return out;
}

// Angle at the corner opposite side a, and its derivatives by a, b, c.
struct AngleWithGradient {
  double angle, da, db, dc;
};
AngleWithGradient corner_angle(double a, double b, double c) {
  const double cosine = (b * b + c * c - a * a) / (2.0 * b * c);
  const double clamped = std::clamp(cosine, -1.0, 1.0);
  const double angle = std::acos(clamped);
  // Past a violated triangle inequality the (clamped) angle is constant: derivative 0, and the
  // triangle rows repair the triangle. A nearly degenerate corner's derivative is capped.
  if (cosine != clamped) return {angle, 0.0, 0.0, 0.0};
  const double sine = std::max(std::sqrt(std::max(0.0, 1.0 - clamped * clamped)), 1e-6);
  const double dcos_da = -a / (b * c);
  const double dcos_db = (b * b - c * c + a * a) / (2.0 * b * b * c);
  const double dcos_dc = (c * c - b * b + a * a) / (2.0 * c * c * b);
  return {angle, -dcos_da / sine, -dcos_db / sine, -dcos_dc / sine};
}

// A Jacobian assembled row by row into compressed row-major arrays, then turned into the
// column-major matrix in one counting pass: the matrix setFromTriplets gave (the same entries,
// explicit zeros included; a bar repeated in a row is summed, as there), without sorting a
// triplet per entry. Most rows come with their bars ascending and distinct and cost no sort.
class RowMajorBuilder {
 public:
  void reserve(size_t rows, size_t entries) {
    starts_.reserve(rows + 1);
    bars_.reserve(entries);
    values_.reserve(entries);
  }
  void add(int bar, double value) {
    bars_.push_back(bar);
    values_.push_back(value);
  }
  // Closes the row; sorts its entries by bar (summing repeats) unless they came in order.
  void end_row() {
    const int begin = starts_.back(), end = static_cast<int>(bars_.size());
    bool sorted = true;
    for (int k = begin + 1; k < end && sorted; ++k) sorted = bars_[k - 1] < bars_[k];
    if (!sorted) {
      scratch_.clear();
      for (int k = begin; k < end; ++k) scratch_.emplace_back(bars_[k], values_[k]);
      std::sort(scratch_.begin(), scratch_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      // Repeated bars are summed, as setFromTriplets summed them.
      int out = begin;
      for (const auto& [bar, value] : scratch_) {
        if (out > begin && bars_[out - 1] == bar) {
          values_[out - 1] += value;
        } else {
          bars_[out] = bar;
          values_[out] = value;
          ++out;
        }
      }
      bars_.resize(out);
      values_.resize(out);
    }
    starts_.push_back(static_cast<int>(bars_.size()));
  }
  // Drops the entries added since the last end_row.
  void discard_row() {
    bars_.resize(starts_.back());
    values_.resize(starts_.back());
  }
  Eigen::SparseMatrix<double> to_matrix(int cols) const {
    const int rows = static_cast<int>(starts_.size()) - 1;
    const Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>> m(
        rows, cols, static_cast<int>(bars_.size()), starts_.data(), bars_.data(), values_.data());
    return Eigen::SparseMatrix<double>(m);
  }

 private:
  std::vector<int> starts_{0};
  std::vector<int> bars_;
  std::vector<double> values_;
  std::vector<std::pair<int, double>> scratch_;
};

}  // namespace

std::string_view to_string(RelaxMode mode) {
  switch (mode) {
    case RelaxMode::standard: return "default";
    case RelaxMode::paper: return "paper";
  }
  return "?";
}

std::string_view to_string(RowKind kind) {
  switch (kind) {
    case RowKind::equilibrium: return "equilibrium";
    case RowKind::pressure: return "pressure";
    case RowKind::strain_anchor: return "strain_anchor";
    case RowKind::region_pressure: return "region_pressure";
    case RowKind::developability: return "developability";
    case RowKind::boundary_angle: return "boundary_angle";
    case RowKind::triangle: return "triangle";
    case RowKind::sewn: return "sewn";
    case RowKind::damping: return "damping";
    case RowKind::smoothing: return "smoothing";
  }
  return "?";
}

RelaxModel build_relax_model(const Garment& garment, const RelaxModelOptions& options) {
  RelaxModel m;
  m.garment = &garment;
  m.mode = options.mode;
  m.pressure_model = options.mode == RelaxMode::paper ? PressureModel::paper : garment.material.pressure_model;
  m.developability_weight = options.developability_weight;
  m.triangle_margin = options.triangle_margin.value_or(options.mode == RelaxMode::paper ? 1e-2 : 1e-3);
  m.boundary_angle_margin = options.boundary_angle_margin.value_or(options.mode == RelaxMode::paper ? 0.0 : 1e-3);
  const int np = static_cast<int>(garment.pieces.size());
  m.bar_offset.assign(np + 1, 0);
  m.face_offset.assign(np + 1, 0);
  for (int p = 0; p < np; ++p) {
    const Piece& piece = garment.pieces[p];
    if (piece.mesh.face_count() == 0)
      throw Error(ErrorCode::bad_mesh, "piece '" + piece.name + "' has no faces", "give every piece a triangle mesh");
    if (static_cast<int>(piece.topology.face_edges.size()) != piece.mesh.face_count() ||
        static_cast<int>(piece.edge_kind.size()) != piece.topology.edge_count())
      throw Error(ErrorCode::internal, "piece '" + piece.name + "': topology or edge kinds out of date with its mesh",
                  "rebuild the topology and edge kinds after changing the mesh");
    m.bar_offset[p + 1] = m.bar_offset[p] + piece.topology.edge_count();
    m.face_offset[p + 1] = m.face_offset[p] + piece.mesh.face_count();
  }
  m.bar_count = m.bar_offset[np];
  m.lengths.resize(m.bar_count);
  m.sewn.assign(m.bar_count, 0);
  m.face_bars.resize(m.face_offset[np]);

  std::vector<PressureGeometry> geometry;
  geometry.reserve(np);
  double mean_edge = 0;
  for (int p = 0; p < np; ++p) {
    const Piece& piece = garment.pieces[p];
    const auto l = edge_lengths(piece.mesh, piece.topology);
    for (int e = 0; e < piece.topology.edge_count(); ++e) {
      m.lengths[m.bar_offset[p] + e] = l[e];
      mean_edge += l[e];
      if (piece.edge_kind[e] == EdgeKind::sewn) m.sewn[m.bar_offset[p] + e] = 1;
    }
    for (int f = 0; f < piece.mesh.face_count(); ++f)
      for (int k = 0; k < 3; ++k) m.face_bars[m.face_offset[p] + f][k] = m.bar_offset[p] + piece.topology.face_edges[f][k];
    geometry.push_back(pressure_geometry(piece.mesh, piece.topology));
    m.widths.insert(m.widths.end(), geometry.back().widths.begin(), geometry.back().widths.end());
    if (geometry.back().clamped_widths > 0)
      m.warnings.push_back("piece '" + piece.name + "': " + std::to_string(geometry.back().clamped_widths) +
                           " non-Delaunay edges (opposite angles summing to more than pi) got membrane width 0");
  }
  mean_edge /= std::max(1, m.bar_count);

  // Nodes: singletons, merged by the sewn groups.
  m.node_of.resize(np);
  for (int p = 0; p < np; ++p) m.node_of[p].assign(garment.pieces[p].mesh.vertex_count(), -1);
  for (const auto& group : garment.sewn_nodes) {
    const int id = static_cast<int>(m.nodes.size());
    std::vector<VertexRef> members;
    for (const VertexRef& r : group) {
      if (r.piece < 0 || r.piece >= np || r.vertex < 0 || r.vertex >= garment.pieces[r.piece].mesh.vertex_count())
        throw Error(ErrorCode::internal, "a sewn node refers to a vertex that does not exist",
                    "rebuild the seams after changing the pieces");
      if (m.node_of[r.piece][r.vertex] >= 0) continue;
      m.node_of[r.piece][r.vertex] = id;
      members.push_back(r);
    }
    if (!members.empty()) m.nodes.push_back(std::move(members));
  }
  for (int p = 0; p < np; ++p)
    for (int v = 0; v < garment.pieces[p].mesh.vertex_count(); ++v)
      if (m.node_of[p][v] < 0 && garment.pieces[p].topology.vertex_edges.size(v) > 0) {
        m.node_of[p][v] = static_cast<int>(m.nodes.size());
        m.nodes.push_back({VertexRef{p, v}});
      }
  const int nn = static_cast<int>(m.nodes.size());
  m.node_normal.resize(nn);
  m.node_tangents.resize(nn);
  m.node_area.assign(nn, 0.0);
  std::vector<Vec3> node_curvature(nn, Vec3::Zero());
  for (int i = 0; i < nn; ++i) {
    Vec3 n = Vec3::Zero();
    for (const VertexRef& r : m.nodes[i]) {
      n += geometry[r.piece].normals[r.vertex];
      m.node_area[i] += geometry[r.piece].vertex_areas[r.vertex];
      node_curvature[i] += geometry[r.piece].curvature_vectors[r.vertex];
    }
    if (n.norm() < 1e-12) n = geometry[m.nodes[i][0].piece].normals[m.nodes[i][0].vertex];
    if (n.norm() < 1e-12) n = Vec3::UnitZ();
    n.normalize();
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(n[k]) < std::abs(n[axis])) axis = k;
    const Vec3 tx = n.cross(Vec3::Unit(axis)).normalized();
    m.node_normal[i] = n;
    m.node_tangents[i] = {tx, n.cross(tx)};
  }

  // Per node: the bars at its members, with unit directions away from the node.
  struct BarAt {
    int bar;
    Vec3 t;
    double width;
    double theta;
  };
  auto bars_at = [&](int node) {
    std::vector<BarAt> out;
    for (const VertexRef& r : m.nodes[node]) {
      const Piece& piece = garment.pieces[r.piece];
      const Topology& topo = piece.topology;
      for (const int* it = topo.vertex_edges.begin(r.vertex); it != topo.vertex_edges.end(r.vertex); ++it) {
        const int e = *it;
        const Vec3 d = piece.mesh.positions[topo.other_vertex(e, r.vertex)] - piece.mesh.positions[r.vertex];
        const double len = d.norm();
        if (len == 0) continue;
        out.push_back({m.bar_offset[r.piece] + e, d / len, geometry[r.piece].widths[e],
                       paper_theta(piece.mesh, topo, e, r.vertex)});
      }
    }
    return out;
  };

  const bool membrane = m.pressure_model == PressureModel::membrane;
  const double k = garment.material.stiffness;
  m.paper_equilibrium.resize(nn);
  // Per node, the normal load: the normal component of the net bar force, in the units of the
  // node's equilibrium rows (so that smoothing weights compare with theirs). Under the membrane
  // model it is the node's pressure, so pressure anchors take their row from it too.
  const bool smoothing = options.mode == RelaxMode::standard && options.smoothing_weight > 0;
  std::vector<std::vector<std::pair<int, double>>> normal_load(nn);
  for (int i = 0; i < nn; ++i) {
    const auto bars = bars_at(i);
    if (membrane || smoothing) {
      for (const BarAt& b : bars) {
        const double proj = -b.t.dot(m.node_normal[i]);
        if (!membrane)
          normal_load[i].emplace_back(b.bar, proj);
        else if (m.node_area[i] > 0)
          normal_load[i].emplace_back(b.bar, 1000.0 * k * b.width * proj / m.node_area[i]);
      }
      normal_load[i] = merged(normal_load[i]);
    }
    for (int c = 0; c < 2; ++c) {
      RelaxModel::LinearRow row;
      row.kind = RowKind::equilibrium;
      row.node = i;
      std::vector<std::pair<int, double>> unit;
      for (const BarAt& b : bars) {
        const double proj = m.node_tangents[i][c].dot(b.t);
        unit.emplace_back(b.bar, proj);
        if (membrane) {
          // Tangential force per vertex area, Pa: N/m * mm / mm^2 = 1000 Pa.
          if (m.node_area[i] > 0) row.coeffs.emplace_back(b.bar, 1000.0 * k * b.width * proj / m.node_area[i]);
        } else {
          row.coeffs.emplace_back(b.bar, proj);
        }
      }
      m.paper_equilibrium[i][c] = merged(unit);
      row.coeffs = merged(row.coeffs);
      m.linear_rows.push_back(std::move(row));
    }
  }

  // Smoothing rows: one per pair of nodes joined by a bar, the difference of their normal loads.
  // Tangent equilibrium and flatness leave whole families of strain fields open (on a tube with
  // one anchor, any hoop strain linear along the axis balances and lays flat); of those, these
  // rows pick the one whose pressure on the body varies least, which is what a designer who
  // placed one anchor means. Sewn bars join the same nodes as their partners: one row per pair.
  if (smoothing) {
    std::vector<std::pair<int, int>> pairs;
    for (int p = 0; p < np; ++p) {
      const Topology& topo = garment.pieces[p].topology;
      for (int e = 0; e < topo.edge_count(); ++e) {
        const int a = m.node_of[p][topo.edges[e][0]], b = m.node_of[p][topo.edges[e][1]];
        if (a >= 0 && b >= 0 && a != b) pairs.emplace_back(std::min(a, b), std::max(a, b));
      }
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    for (const auto& [a, b] : pairs) {
      RelaxModel::LinearRow row;
      row.kind = RowKind::smoothing;
      row.node = a;
      row.weight = options.smoothing_weight;
      row.coeffs = normal_load[a];
      for (const auto& [bar, v] : normal_load[b]) row.coeffs.emplace_back(bar, -v);
      row.coeffs = merged(row.coeffs);
      m.linear_rows.push_back(std::move(row));
    }
  }

  // The pressure at a node under the garment's model, as coefficients on the bars' strains:
  // nullopt where the model is undefined there (eq. 5 where kappa_H is about 0; a node without
  // area under the membrane model).
  const auto paper_curvature = [&](int node) {
    const double area = m.node_area[node];
    return area > 0 ? node_curvature[node].dot(m.node_normal[node]) / (2.0 * area) : 0.0;
  };
  const auto pressure_coeffs_at =
      [&](int node, const std::vector<BarAt>& bars) -> std::optional<std::vector<std::pair<int, double>>> {
    if (membrane) {
      if (!(m.node_area[node] > 0)) return std::nullopt;
      return normal_load[node];
    }
    const double kappa = paper_curvature(node);
    if (!(std::abs(kappa) * mean_edge >= paper_flat_curvature_threshold)) return std::nullopt;
    std::vector<std::pair<int, double>> coeffs;
    for (const BarAt& b : bars)
      coeffs.emplace_back(b.bar, garment.material.s * (-b.t.dot(m.node_normal[node])) * b.theta / (two_pi * kappa));
    return merged(coeffs);
  };
  // A node's pressure coefficients; with node_pressures, computed once for all here.
  const auto node_pressure_at = [&](int node) -> std::optional<std::vector<std::pair<int, double>>> {
    if (options.node_pressures) return m.node_pressure_coeffs[node];
    return pressure_coeffs_at(node, membrane ? std::vector<BarAt>{} : bars_at(node));
  };
  if (options.node_pressures) {
    m.node_pressure_coeffs.resize(nn);
    for (int i = 0; i < nn; ++i)
      m.node_pressure_coeffs[i] = pressure_coeffs_at(i, membrane ? std::vector<BarAt>{} : bars_at(i));
  }

  // Anchors.
  int total_vertices = 0, anchor_count = 0;
  for (const Piece& piece : garment.pieces) {
    total_vertices += piece.mesh.vertex_count();
    anchor_count += static_cast<int>(piece.anchors.size());
  }
  // A pressure region weighs as one anchor: its row asks one figure, the region's mean.
  anchor_count += static_cast<int>(garment.pressure_regions.size());
  m.anchor_weight = anchor_count > 0 ? static_cast<double>(total_vertices) / anchor_count : 1.0;
  for (int p = 0; p < np; ++p) {
    const Piece& piece = garment.pieces[p];
    for (int a = 0; a < static_cast<int>(piece.anchors.size()); ++a) {
      const Anchor& anchor = piece.anchors[a];
      if (anchor.vertex < 0 || anchor.vertex >= piece.mesh.vertex_count() || m.node_of[p][anchor.vertex] < 0)
        throw Error(ErrorCode::internal,
                    "piece '" + piece.name + "': anchor " + std::to_string(a) + " is not snapped to a vertex of a face",
                    "place anchors before solving");
      RelaxModel::AnchorInfo info;
      info.piece = p;
      info.index = a;
      info.node = m.node_of[p][anchor.vertex];
      info.target = anchor.target;
      info.value = anchor.value;
      const auto bars = bars_at(info.node);
      const std::string where = "piece '" + piece.name + "', anchor " + std::to_string(a) + " (vertex " +
                                std::to_string(anchor.vertex) + ")";
      if (auto coeffs = node_pressure_at(info.node)) {
        info.pressure_coeffs = std::move(*coeffs);
      } else if (!membrane && anchor.target == AnchorTarget::pressure) {
        info.has_row = false;
        m.warnings.push_back(where + ": the mean curvature is " + std::to_string(paper_curvature(info.node)) +
                             " 1/mm, so the paper's eq. 5 (which divides by it) is undefined there; the anchor "
                             "is ignored. Move it to a curved place, or use pressure_model 'membrane'");
      }
      auto add_anchor_row = [&](RowKind kind, decltype(info.pressure_coeffs) coeffs) {
        RelaxModel::LinearRow row;
        row.kind = kind;
        row.coeffs = std::move(coeffs);
        row.target = anchor.value;
        row.weight = m.anchor_weight;
        row.node = info.node;
        row.anchor_piece = p;
        row.anchor_index = a;
        m.linear_rows.push_back(std::move(row));
      };
      if (anchor.target == AnchorTarget::pressure) {
        if (info.has_row) add_anchor_row(RowKind::pressure, info.pressure_coeffs);
      } else {
        // A strain anchor fixes the strain of every bar at its vertex (all members of its node).
        std::vector<int> seen;
        for (const BarAt& b : bars) {
          if (std::find(seen.begin(), seen.end(), b.bar) != seen.end()) continue;
          seen.push_back(b.bar);
          add_anchor_row(RowKind::strain_anchor, {{b.bar, 1.0}});
        }
      }
      m.anchors.push_back(std::move(info));
    }
  }

  // Pressure regions: the mean of the nodes' pressures over the region, each node weighted by
  // the areas of its members the region holds (a sewn node's members all lie at one point), so
  // that the row asks exactly the mean the pressure map measures over the region.
  for (int r = 0; r < static_cast<int>(garment.pressure_regions.size()); ++r) {
    const PressureRegion& region = garment.pressure_regions[r];
    const auto in_region = region_vertices(garment, region);
    std::vector<double> weight(nn, 0.0);
    for (int p = 0; p < np; ++p)
      for (int v = 0; v < garment.pieces[p].mesh.vertex_count(); ++v)
        if (in_region[p][v] && m.node_of[p][v] >= 0) weight[m.node_of[p][v]] += geometry[p].vertex_areas[v];
    RelaxModel::RegionInfo info;
    info.region = r;
    info.value = region.value;
    std::vector<std::pair<int, double>> coeffs;
    std::vector<std::pair<int, std::vector<std::pair<int, double>>>> held;  // (node, its pressure's coefficients)
    for (int i = 0; i < nn; ++i) {
      if (!(weight[i] > 0)) continue;
      auto node_coeffs = node_pressure_at(i);
      if (!node_coeffs) {
        ++info.undefined_nodes;
        continue;
      }
      ++info.nodes;
      info.area += weight[i];
      for (const auto& [bar, c] : *node_coeffs) coeffs.emplace_back(bar, weight[i] * c);
      if (region.evenness > 0) held.emplace_back(i, std::move(*node_coeffs));
    }
    const std::string where = "pressure region '" + region.name + "'";
    if (info.nodes == 0) {
      info.has_row = false;
      m.warnings.push_back(
          info.undefined_nodes > 0
              ? where + ": the pressure model is undefined at every vertex it holds (" +
                    std::to_string(info.undefined_nodes) + "), so it is ignored" +
                    (membrane ? std::string() : ": eq. 5 divides by the mean curvature, 0 there")
              : where + ": it holds no vertex with area off the openings, so it is ignored");
    } else {
      for (auto& [bar, c] : coeffs) c /= info.area;
      info.pressure_coeffs = merged(coeffs);
      if (info.undefined_nodes > 0)
        m.warnings.push_back(where + ": " + std::to_string(info.undefined_nodes) + " of its " +
                             std::to_string(info.undefined_nodes + info.nodes) +
                             " vertices are left out of its mean, where eq. 5 is undefined (mean curvature about 0)");
      RelaxModel::LinearRow row;
      row.kind = RowKind::region_pressure;
      row.coeffs = info.pressure_coeffs;
      row.target = region.value;
      row.weight = m.anchor_weight;
      row.region = r;
      m.linear_rows.push_back(std::move(row));
      // Evenness: every node asked the region's pressure, the squares of the weights summing to
      // the mean row's times evenness^2, shared by area.
      for (auto& [node, node_coeffs] : held) {
        RelaxModel::LinearRow even;
        even.kind = RowKind::region_pressure;
        even.coeffs = std::move(node_coeffs);
        even.target = region.value;
        even.weight = m.anchor_weight * region.evenness * std::sqrt(weight[node] / info.area);
        even.node = node;
        even.region = r;
        m.linear_rows.push_back(std::move(even));
      }
    }
    m.regions.push_back(std::move(info));
  }

  // Angle rows, one per vertex with faces.
  for (int p = 0; p < np; ++p) {
    const Piece& piece = garment.pieces[p];
    const Topology& topo = piece.topology;
    for (int v = 0; v < piece.mesh.vertex_count(); ++v) {
      if (topo.vertex_faces.size(v) == 0) continue;
      RelaxModel::AngleRow row;
      row.piece = p;
      row.vertex = v;
      row.interior = !topo.is_boundary_vertex[v];
      for (const int* it = topo.vertex_faces.begin(v); it != topo.vertex_faces.end(v); ++it)
        for (int c = 0; c < 3; ++c)
          if (piece.mesh.triangles[*it][c] == v) row.corners.emplace_back(m.face_offset[p] + *it, c);
      m.angle_rows.push_back(std::move(row));
    }
  }
  return m;
}

std::vector<double> relaxed_lengths(const RelaxModel& model, const Eigen::VectorXd& values, RelaxVariables vars) {
  std::vector<double> rest(model.bar_count);
  for (int b = 0; b < model.bar_count; ++b) {
    const double eps = vars == RelaxVariables::root ? values[b] * values[b] : values[b];
    rest[b] = model.lengths[b] / (1.0 + eps);
  }
  return rest;
}

std::vector<double> relaxed_angle_sums(const RelaxModel& model, const std::vector<double>& rest) {
  std::vector<double> sums(model.angle_rows.size(), 0.0);
  for (size_t r = 0; r < model.angle_rows.size(); ++r)
    for (const auto& [f, c] : model.angle_rows[r].corners) {
      const auto& fb = model.face_bars[f];
      sums[r] += angle_from_lengths(rest[fb[c]], rest[fb[(c + 1) % 3]], rest[fb[(c + 2) % 3]]);
    }
  return sums;
}

RowEvaluation evaluate_rows(const RelaxModel& model, const Eigen::VectorXd& values, RelaxVariables vars,
                            const RowSelection& selection) {
  const int nb = model.bar_count;
  const bool root = vars == RelaxVariables::root;
  const bool with_jacobian = selection.jacobian;
  // d eps / d value and d l0 / d value per bar.
  std::vector<double> eps(nb), deps(nb), rest(nb), drest(nb);
  for (int b = 0; b < nb; ++b) {
    const double v = values[b];
    eps[b] = root ? v * v : v;
    deps[b] = root ? 2.0 * v : 1.0;
    rest[b] = model.lengths[b] / (1.0 + eps[b]);
    drest[b] = -model.lengths[b] / ((1.0 + eps[b]) * (1.0 + eps[b])) * deps[b];
  }
  // This runs several times per solver iteration (every line-search trial): the row buffers are
  // sized once, from the model, instead of growing row by row.
  const size_t linear_rows = selection.linear_rows ? model.linear_rows.size() : 0;
  const size_t max_rows = linear_rows + model.angle_rows.size() + model.face_bars.size() + (root ? nb : 0);
  RowEvaluation out;
  std::vector<double> residual, weight;
  residual.reserve(max_rows);
  weight.reserve(max_rows);
  out.kinds.reserve(max_rows);
  out.where.reserve(max_rows);
  RowMajorBuilder jacobian;
  if (with_jacobian) {
    size_t max_entries = 3 * model.face_bars.size() + (root ? nb : 0);
    for (size_t i = 0; i < linear_rows; ++i) max_entries += model.linear_rows[i].coeffs.size();
    for (const auto& row : model.angle_rows) max_entries += 3 * row.corners.size();
    jacobian.reserve(max_rows, max_entries);
  }
  auto add_row = [&](RowKind kind, double r, double w, int at) {
    residual.push_back(r);
    weight.push_back(w);
    out.kinds.push_back(kind);
    out.where.push_back(at);
  };
  for (size_t i = 0; i < linear_rows; ++i) {
    const auto& row = model.linear_rows[i];
    double r = -row.target;
    for (const auto& [b, c] : row.coeffs) r += c * eps[b];
    add_row(row.kind, r, row.weight, static_cast<int>(i));
    if (!with_jacobian) continue;
    for (const auto& [b, c] : row.coeffs) jacobian.add(b, c * deps[b]);
    jacobian.end_row();
  }
  const bool all_boundary_angles = selection.boundary_angle_rows == InequalityRows::all;
  for (size_t i = 0; i < model.angle_rows.size(); ++i) {
    const auto& row = model.angle_rows[i];
    double sum = 0;
    if (with_jacobian) {
      for (const auto& [f, c] : row.corners) {
        const auto& fb = model.face_bars[f];
        const int a = fb[c], b = fb[(c + 1) % 3], d = fb[(c + 2) % 3];
        const AngleWithGradient g = corner_angle(rest[a], rest[b], rest[d]);
        sum += g.angle;
        jacobian.add(a, g.da * drest[a]);
        jacobian.add(b, g.db * drest[b]);
        jacobian.add(d, g.dc * drest[d]);
      }
    } else {
      for (const auto& [f, c] : row.corners) {
        const auto& fb = model.face_bars[f];
        sum += angle_from_lengths(rest[fb[c]], rest[fb[(c + 1) % 3]], rest[fb[(c + 2) % 3]]);
      }
    }
    const double r = sum - (row.interior ? two_pi : two_pi - model.boundary_angle_margin);
    if (!row.interior && !(r > 0) && !all_boundary_angles) {
      if (with_jacobian) jacobian.discard_row();
      continue;
    }
    add_row(row.interior ? RowKind::developability : RowKind::boundary_angle, r, model.developability_weight,
            static_cast<int>(i));
    if (with_jacobian) jacobian.end_row();
  }
  const bool all_triangles = selection.triangle_rows == InequalityRows::all;
  for (size_t f = 0; f < model.face_bars.size(); ++f) {
    const auto& fb = model.face_bars[f];
    const int longest = longest_side(rest[fb[0]], rest[fb[1]], rest[fb[2]]);
    const int kb = fb[longest], ib = fb[(longest + 1) % 3], jb = fb[(longest + 2) % 3];
    const double r = rest[ib] + rest[jb] - (1.0 + model.triangle_margin) * rest[kb];
    if (!(r < 0) && !all_triangles) continue;
    add_row(RowKind::triangle, r, 1.0, static_cast<int>(f));
    if (!with_jacobian) continue;
    jacobian.add(ib, drest[ib]);
    jacobian.add(jb, drest[jb]);
    jacobian.add(kb, -(1.0 + model.triangle_margin) * drest[kb]);
    jacobian.end_row();
  }
  if (root)
    for (int b = 0; b < nb; ++b) {
      if (model.sewn[b])
        add_row(RowKind::sewn, values[b], 1.0, b);
      else
        add_row(RowKind::damping, 0.0, 1.0, b);
      if (!with_jacobian) continue;
      jacobian.add(b, 1.0);
      jacobian.end_row();
    }
  const int rows = static_cast<int>(residual.size());
  out.residual = Eigen::Map<Eigen::VectorXd>(residual.data(), rows);
  out.weight = Eigen::Map<Eigen::VectorXd>(weight.data(), rows);
  if (with_jacobian) out.jacobian = jacobian.to_matrix(nb);
  return out;
}

AngleSumCurvature angle_sum_curvature(const RelaxModel& model, const Eigen::VectorXd& eps,
                                      const std::vector<double>& multipliers) {
  // Per face: the weight of each corner's angle (the multiplier of its vertex's row).
  std::vector<std::array<double, 3>> corner_weight(model.face_bars.size(), {0.0, 0.0, 0.0});
  for (size_t r = 0; r < model.angle_rows.size(); ++r)
    if (multipliers[r] != 0)
      for (const auto& [f, c] : model.angle_rows[r].corners) corner_weight[f][c] += multipliers[r];
  AngleSumCurvature out;
  out.bar_count = model.bar_count;
  for (size_t f = 0; f < model.face_bars.size(); ++f) {
    const auto& cw = corner_weight[f];
    if (cw[0] == 0 && cw[1] == 0 && cw[2] == 0) continue;
    const auto& fb = model.face_bars[f];
    double l[3], dl[3], d2l[3];
    for (int k = 0; k < 3; ++k) {
      const double e = eps[fb[k]], L = model.lengths[fb[k]];
      l[k] = L / (1.0 + e);
      dl[k] = -L / ((1.0 + e) * (1.0 + e));
      d2l[k] = 2.0 * L / ((1.0 + e) * (1.0 + e) * (1.0 + e));
    }
    // phi(l) = sum_c cw[c] * angle_c(l); gradient in l analytically, Hessian in l by central
    // differences of the analytic gradient.
    auto gradient = [&](const double* lv, double* g) {
      g[0] = g[1] = g[2] = 0;
      for (int c = 0; c < 3; ++c) {
        if (cw[c] == 0) continue;
        const int a = c, b = (c + 1) % 3, d = (c + 2) % 3;
        const AngleWithGradient ag = corner_angle(lv[a], lv[b], lv[d]);
        g[a] += cw[c] * ag.da;
        g[b] += cw[c] * ag.db;
        g[d] += cw[c] * ag.dc;
      }
    };
    double g0[3], hl[3][3];
    gradient(l, g0);
    for (int j = 0; j < 3; ++j) {
      double lp[3] = {l[0], l[1], l[2]}, lm[3] = {l[0], l[1], l[2]};
      const double h = 1e-6 * l[j];
      lp[j] += h;
      lm[j] -= h;
      double gp[3], gm[3];
      gradient(lp, gp);
      gradient(lm, gm);
      for (int i = 0; i < 3; ++i) hl[i][j] = (gp[i] - gm[i]) / (2 * h);
    }
    Eigen::Matrix3d block;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        block(i, j) = 0.5 * (hl[i][j] + hl[j][i]) * dl[i] * dl[j];
        if (i == j) block(i, j) += g0[i] * d2l[i];
      }
    out.bars.push_back(fb);
    out.blocks.push_back(block);
  }
  return out;
}

Eigen::SparseMatrix<double> assemble_curvature(const AngleSumCurvature& curvature, double negative_kept) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(9 * curvature.blocks.size());
  for (size_t f = 0; f < curvature.blocks.size(); ++f) {
    Eigen::Matrix3d block = curvature.blocks[f];
    if (negative_kept != 1.0) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> parts(block);
      Eigen::Vector3d kept = parts.eigenvalues();
      for (int k = 0; k < 3; ++k)
        if (kept[k] < 0) kept[k] *= negative_kept;
      block = parts.eigenvectors() * kept.asDiagonal() * parts.eigenvectors().transpose();
    }
    const auto& fb = curvature.bars[f];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) t.emplace_back(fb[i], fb[j], block(i, j));
  }
  Eigen::SparseMatrix<double> out(curvature.bar_count, curvature.bar_count);
  out.setFromTriplets(t.begin(), t.end());
  return out;
}

Eigen::SparseMatrix<double> angle_sum_hessian(const RelaxModel& model, const Eigen::VectorXd& eps,
                                              const std::vector<double>& multipliers, double negative_kept) {
  return assemble_curvature(angle_sum_curvature(model, eps, multipliers), negative_kept);
}

void add_triangle_row_curvature(const RelaxModel& model, const Eigen::VectorXd& eps,
                                const std::vector<std::pair<int, double>>& rows, Eigen::VectorXd& diagonal,
                                double negative_kept) {
  const auto rest = [&](int b) { return model.lengths[b] / (1.0 + eps[b]); };
  for (const auto& [f, multiplier] : rows) {
    const auto& fb = model.face_bars[static_cast<size_t>(f)];
    const int longest = longest_side(rest(fb[0]), rest(fb[1]), rest(fb[2]));
    for (int k = 0; k < 3; ++k) {
      const int b = fb[k];
      const double coeff = k == longest ? -(1.0 + model.triangle_margin) : 1.0;
      const double term = multiplier * coeff * 2.0 * model.lengths[b] / std::pow(1.0 + eps[b], 3);
      diagonal[b] += term > 0 ? term : negative_kept * term;
    }
  }
}

}  // namespace pattern

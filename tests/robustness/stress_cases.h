// Numerical stress cases for the solver and the flattening, shared by the fast subset
// (tests/robustness/stress_test.cpp, default run) and the full sizes (tests/stress/, label
// `stress`). Each case builds a garment that is hard on purpose; the properties checked are the
// same everywhere: nothing non-finite reaches a result, a failure is an Error that says what
// and where (never `internal`), and a rerun is bit-identical.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "pattern/error.h"
#include "pattern/flatten/from_lengths.h"
#include "pattern/garment.h"
#include "pattern/mesh/cut.h"
#include "pattern/mesh/generate.h"
#include "pattern/mesh/geometry.h"
#include "pattern/mesh/sew.h"
#include "pattern/solve/relax.h"
#include "support/garment_fixtures.h"

// OpenBLAS's threads spin while they wait; on a loaded 2-core machine that made every CHOLMOD
// factorisation several times slower (docs/performance.md). One thread for these tests.
extern "C" void openblas_set_num_threads(int) __attribute__((weak));
namespace pattern::stress {
inline const bool blas_single_thread = [] {
  if (openblas_set_num_threads) openblas_set_num_threads(1);
  return true;
}();

using testing::make_garment;
using testing::nearest_vertex;

inline void add_anchor(Garment& g, int piece, int vertex, double value, AnchorTarget target = AnchorTarget::pressure) {
  Anchor a;
  a.target = target;
  a.value = value;
  a.vertex = vertex;
  a.point = g.pieces[piece].mesh.positions[vertex];
  g.pieces[piece].anchors.push_back(a);
}

inline void add_anchor_at(Garment& g, int piece, const Vec3& point, double value, AnchorTarget target = AnchorTarget::pressure) {
  testing::add_anchor(g, piece, point, value, target);
}

// Moves every vertex by a random vector of length up to `amplitude`, drawn from a generator
// seeded by the vertex's position (and `seed`): vertices that coincide, such as the two sides
// of a seam in separate pieces, move together, so the pieces still sew.
inline TriangleMesh with_noise(TriangleMesh mesh, double amplitude, unsigned seed = 7) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& p : mesh.positions) {
    std::uint64_t key = seed;
    for (int k = 0; k < 3; ++k) {
      double c = p[k] + 0.0;  // -0.0 and 0.0 are the same point
      std::uint64_t bits;
      std::memcpy(&bits, &c, sizeof bits);
      key = key * 0x9E3779B97F4A7C15ull ^ bits;
    }
    std::mt19937_64 rng(key);
    Vec3 d(u(rng), u(rng), u(rng));
    if (d.norm() > 1.0) d.normalize();
    p += amplitude * d;
  }
  return mesh;
}

inline TriangleMesh scaled(TriangleMesh mesh, double factor) {
  for (auto& p : mesh.positions) p *= factor;
  return mesh;
}

inline TriangleMesh flipped(TriangleMesh mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

// The faces of `mesh` whose centroid has x < 0 and those with x >= 0: two pieces that share a
// boundary vertex for vertex (a cut, as seams.cut would make it).
inline std::vector<TriangleMesh> split_at_x0(const TriangleMesh& mesh) {
  std::vector<int> left, right;
  for (int f = 0; f < mesh.face_count(); ++f) {
    const auto& t = mesh.triangles[f];
    const double x = mesh.positions[t[0]].x() + mesh.positions[t[1]].x() + mesh.positions[t[2]].x();
    (x < 0 ? left : right).push_back(f);
  }
  return {extract_faces(mesh, left).mesh, extract_faces(mesh, right).mesh};
}

inline CylinderSpec cylinder(double edge, double radius = 54.75) {
  CylinderSpec spec;
  spec.radius = radius;
  spec.height = 100.0 * radius / 54.75;
  spec.edge_length = edge * radius / 54.75;
  return spec;
}

inline Garment shells(const CylinderSpec& spec, const std::function<TriangleMesh(TriangleMesh)>& change = {}) {
  auto s = make_cylinder_half_shells(spec);
  if (change) s[0] = change(s[0]), s[1] = change(s[1]);
  return make_garment({s[0], s[1]});
}

struct Outcome {
  std::optional<RelaxResult> relax;
  std::vector<std::vector<Vec2>> flat;  // per piece, when the flattening ran
  std::optional<Error> error;
  std::string what;  // a summary for messages
};

inline bool finite(double x) { return std::isfinite(x); }

// Runs the solve (and the flattening of every piece) and checks that every number is finite
// and that a failure is an Error with a message, never ErrorCode::internal.
inline Outcome solve_and_check(const Garment& g, RelaxOptions options = {}, bool flatten = true) {
  Outcome out;
  if (!options.tolerance) options.tolerance = 1e-10;
  // The solver's default of 500 iterations is minutes where it stalls (paper mode, or default
  // mode above 1e-12): 50 shows the behaviour.
  if (options.max_iterations == RelaxOptions{}.max_iterations) options.max_iterations = 50;
  try {
    out.relax = relax_lengths(g, options);
  } catch (const Error& e) {
    out.error = e;
    EXPECT_NE(e.code(), ErrorCode::internal) << e.message();
    EXPECT_FALSE(e.message().empty());
    EXPECT_FALSE(e.hint().empty()) << "an error must say what to change: " << e.message();
    return out;
  }
  const RelaxResult& r = *out.relax;
  EXPECT_EQ(r.pieces.size(), g.pieces.size());
  for (size_t p = 0; p < r.pieces.size(); ++p) {
    const auto& piece = r.pieces[p];
    EXPECT_EQ(piece.rest_lengths.size(), static_cast<size_t>(g.pieces[p].topology.edge_count()));
    for (double l : piece.rest_lengths) {
      EXPECT_TRUE(finite(l) && l > 0) << "rest length " << l << " in piece " << p;
      if (!(finite(l) && l > 0)) return out;
    }
    for (double e : piece.strains) {
      EXPECT_TRUE(finite(e)) << "strain " << e;
      if (!finite(e)) return out;
    }
    const RelaxMetrics& m = piece.metrics;
    EXPECT_TRUE(finite(m.E_F) && finite(m.E_theta_max) && finite(m.E_theta_mean) && finite(m.strain_min) &&
                finite(m.strain_max) && finite(m.equilibrium_rms));
    if (m.E_P) EXPECT_TRUE(finite(*m.E_P));
    for (const auto& a : piece.anchors)
      if (a.achieved) EXPECT_TRUE(finite(*a.achieved));
  }
  for (const auto& h : r.history) EXPECT_TRUE(finite(h.delta_norm2) && finite(h.residual_norm2) && finite(h.max_angle_defect));
  for (const auto& d : r.diagnoses) EXPECT_FALSE(d.message.empty()) << d.kind;
  EXPECT_TRUE(finite(r.final_delta_norm2));
  if (!flatten) return out;
  for (size_t p = 0; p < r.pieces.size(); ++p) {
    try {
      const FlattenResult f = flatten_from_lengths(g.pieces[p].mesh, g.pieces[p].topology, r.pieces[p].rest_lengths);
      for (const auto& q : f.positions) EXPECT_TRUE(finite(q.x()) && finite(q.y()));
      EXPECT_TRUE(finite(f.length_error));
      out.flat.push_back(f.positions);
    } catch (const Error& e) {
      EXPECT_NE(e.code(), ErrorCode::internal) << e.message();
      EXPECT_FALSE(e.message().empty());
      out.error = e;
    }
  }
  return out;
}

inline bool bit_identical(const Outcome& a, const Outcome& b) {
  if (a.error || b.error) return a.error.has_value() == b.error.has_value() && (!a.error || a.error->message() == b.error->message());
  if (a.relax->pieces.size() != b.relax->pieces.size() || a.flat.size() != b.flat.size()) return false;
  for (size_t p = 0; p < a.relax->pieces.size(); ++p) {
    const auto& x = a.relax->pieces[p].rest_lengths;
    const auto& y = b.relax->pieces[p].rest_lengths;
    if (x.size() != y.size() || std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) != 0) return false;
  }
  for (size_t p = 0; p < a.flat.size(); ++p)
    if (a.flat[p].size() != b.flat[p].size() ||
        std::memcmp(a.flat[p].data(), b.flat[p].data(), a.flat[p].size() * sizeof(Vec2)) != 0)
      return false;
  return a.relax->iterations == b.relax->iterations;
}

inline double mean_strain(const RelaxResult& r) {
  double sum = 0;
  size_t n = 0;
  for (const auto& p : r.pieces)
    for (double e : p.strains) sum += e, ++n;
  return n ? sum / static_cast<double>(n) : 0.0;
}

// ---- The cases, parameterised by the mesh's edge length (mm at r = 54.75) ----------------

// Vertex noise of `fraction` of the edge length: finite results, and the mean strain moves
// by an amount that shrinks with the noise (the sensitivity is recorded as a test property).
inline void noise_moves_results_continuously(double edge) {
  const auto spec = cylinder(edge);
  Garment clean = shells(spec);
  add_anchor_at(clean, 0, Vec3(0, spec.radius, spec.height / 2), 50.0);
  const Outcome base = solve_and_check(clean);
  ASSERT_FALSE(base.error) << base.error->message();
  const double eps0 = mean_strain(*base.relax);
  double previous_change = 0;
  std::vector<double> changes;
  for (double fraction : {0.001, 0.01, 0.1}) {
    Garment noisy = shells(spec, [&](TriangleMesh m) { return with_noise(m, fraction * edge); });
    ASSERT_EQ(noisy.sewn_nodes.size(), clean.sewn_nodes.size()) << "the noise must keep the seams sewn";
    add_anchor_at(noisy, 0, Vec3(0, spec.radius, spec.height / 2), 50.0);
    const Outcome o = solve_and_check(noisy);
    if (o.error) {
      ADD_FAILURE() << "noise " << fraction << ": " << o.error->message();
      continue;
    }
    const double change = std::abs(mean_strain(*o.relax) - eps0) / eps0;
    ::testing::Test::RecordProperty("relative_mean_strain_change_at_noise_" + std::to_string(fraction), std::to_string(change));
    // Continuity: more noise moves the mean strain more, never back, and the change shrinks
    // with the noise. It is not small: a rough surface cannot be laid flat in tension without a
    // compromise in equilibrium, and the least-squares compromise lowers the tension as the
    // noise grows (measured: 0.7%, 35%, 80% at 8 mm and 13% at 4 mm for 0.1%, 1%, 10%;
    // docs/solver.md).
    EXPECT_GE(change + 1e-3, previous_change) << "noise " << fraction;
    previous_change = change;
    changes.push_back(change);
  }
  if (changes.size() == 3) EXPECT_LE(changes.front(), 0.5 * changes.back()) << "0.1% noise moved it as much as 10%";
}

// Needle triangles (one vertex pulled almost onto the opposite edge) and caps (a vertex pulled
// almost onto the opposite edge's midpoint from the other side).
inline void needles_and_caps_give_finite_results_or_clear_errors(double edge) {
  const auto spec = cylinder(edge);
  for (double squeeze : {1e-3, 1e-6}) {
    auto s = make_cylinder_half_shells(spec);
    // Collapse one interior triangle of the first shell into a needle: move vertex c of face f
    // toward the midpoint of its opposite edge.
    TriangleMesh& m = s[0];
    const Topology topo = build_topology(m);
    int face = -1;
    for (int f = 0; f < m.face_count() && face < 0; ++f) {
      bool interior = true;
      for (int k = 0; k < 3; ++k) interior &= !topo.is_boundary_vertex[m.triangles[f][k]];
      if (interior && f > m.face_count() / 3) face = f;
    }
    ASSERT_GE(face, 0);
    const auto t = m.triangles[face];
    const Vec3 mid = 0.5 * (m.positions[t[0]] + m.positions[t[1]]);
    m.positions[t[2]] = mid + squeeze * (m.positions[t[2]] - mid);
    Garment g = make_garment({s[0], s[1]});
    add_anchor_at(g, 1, Vec3(0, -spec.radius, spec.height / 2), 50.0);
    const Outcome o = solve_and_check(g);
    if (o.error) ::testing::Test::RecordProperty("needle_" + std::to_string(squeeze), o.error->message());
  }
}

// A flat disk: kappa_H = 0 everywhere, so eq. 5 (and the membrane pressure) is undefined at a
// pressure anchor; the solver must say so (a diagnosis or an error), not divide by zero.
inline void near_flat_pressure_anchor_is_diagnosed(double edge) {
  CapSpec spec;
  spec.radius = 50;
  spec.edge_length = edge;
  for (auto model : {PressureModel::membrane, PressureModel::paper}) {
    Garment g = make_garment({make_flat_disk(spec)}, false);
    g.material.pressure_model = model;
    add_anchor_at(g, 0, Vec3(0, 0, 0), 50.0);
    RelaxOptions options;
    if (model == PressureModel::paper) options.mode = RelaxMode::paper;
    const Outcome o = solve_and_check(g, options);
    if (!o.error) {
      EXPECT_FALSE(o.relax->diagnoses.empty() && o.relax->warnings.empty())
          << "a pressure anchor on a flat region must be diagnosed (" << to_string(model) << ")";
      EXPECT_FALSE(o.relax->pieces[0].anchors.empty());
    }
  }
}

// A saddle cut in two along x = 0 and sewn back: negative Gaussian curvature, a seam.
inline void saddle_with_a_sewn_seam_solves(double edge) {
  SaddleSpec spec;
  spec.edge_length = edge;
  Garment g = make_garment(split_at_x0(make_saddle(spec)));
  ASSERT_FALSE(g.seams.empty()) << "the two halves must sew";
  add_anchor_at(g, 0, Vec3(-25, 0, 0), 0.1, AnchorTarget::strain);
  const Outcome o = solve_and_check(g);
  if (!o.error) EXPECT_LT(o.relax->pieces[0].metrics.E_theta_max, 1e-3);
}

// A cylinder with its normals flipped (pointing inward): a positive pressure would need
// compression. The answer must be a diagnosis naming the anchor, or an error saying so.
inline void pressure_needing_compression_is_diagnosed(double edge) {
  const auto spec = cylinder(edge);
  Garment g = shells(spec, flipped);
  add_anchor_at(g, 0, Vec3(0, spec.radius, spec.height / 2), 50.0);
  const Outcome o = solve_and_check(g);
  if (o.error) {
    EXPECT_TRUE(o.error->code() == ErrorCode::infeasible || o.error->code() == ErrorCode::bad_mesh)
        << to_string(o.error->code()) << ": " << o.error->message() << " (hint: " << o.error->hint() << ")";
  } else {
    bool named = false;
    for (const auto& d : o.relax->diagnoses) named |= d.anchor == 0 && d.vertex == g.pieces[0].anchors[0].vertex;
    EXPECT_TRUE(named) << "no diagnosis names the anchor whose pressure needs compression";
  }
}

// Two anchors one edge apart asking 5 Pa and 5000 Pa.
inline void contradictory_anchors_close_together_are_finite(double edge) {
  const auto spec = cylinder(edge);
  Garment g = shells(spec);
  const int v = nearest_vertex(g.pieces[0].mesh, Vec3(0, spec.radius, spec.height / 2));
  const Topology& topo = g.pieces[0].topology;
  const int w = topo.other_vertex(*topo.vertex_edges.begin(v), v);
  add_anchor(g, 0, v, 5.0);
  add_anchor(g, 0, w, 5000.0);
  const Outcome o = solve_and_check(g);
  if (!o.error) {
    const auto& anchors = o.relax->pieces[0].anchors;
    ASSERT_EQ(anchors.size(), 2u);
    const bool met = anchors[0].achieved && anchors[1].achieved && std::abs(*anchors[0].achieved - 5) < 0.05 &&
                     std::abs(*anchors[1].achieved - 5000) < 50;
    if (!met) EXPECT_FALSE(o.relax->diagnoses.empty()) << "unmet anchors must be diagnosed";
  }
}

// Pressures from 1e-3 to 1e5 Pa on the demo cylinder.
inline void extreme_pressures_give_finite_results(double edge, const std::vector<double>& pressures) {
  const auto spec = cylinder(edge);
  for (double p : pressures) {
    SCOPED_TRACE("pressure " + std::to_string(p) + " Pa");
    Garment g = shells(spec);
    add_anchor_at(g, 0, Vec3(0, spec.radius, spec.height / 2), p);
    const Outcome o = solve_and_check(g);
    if (!o.error && o.relax->converged && o.relax->pieces[0].anchors[0].achieved)
      EXPECT_NEAR(*o.relax->pieces[0].anchors[0].achieved, p, 1e-3 * p + 1e-9);
  }
}

// The same cylinder from metres (r = 54.75 m) down to micrometres (r = 54.75 um): the strains
// must not depend on the scale. A pressure anchor's pressure scales by 1 / s (Laplace's law,
// p = T / R, keeps the strain); a strain anchor is scale-free as it is. The iteration, too, must
// not depend on the unit: unconverged runs must stop at the same strains.
inline void mesh_scale_does_not_change_strains(double edge, const std::vector<double>& scales, AnchorTarget target) {
  std::optional<double> reference;
  for (double s : scales) {
    SCOPED_TRACE("scale " + std::to_string(s));
    const auto spec = cylinder(edge);
    auto sh = make_cylinder_half_shells(spec);
    Garment g = make_garment({scaled(sh[0], s), scaled(sh[1], s)});
    const Vec3 at = s * Vec3(0, spec.radius, spec.height / 2);
    if (target == AnchorTarget::pressure)
      add_anchor_at(g, 0, at, 50.0 / s);
    else
      add_anchor_at(g, 0, at, 0.1, AnchorTarget::strain);
    const Outcome o = solve_and_check(g);
    if (o.error) {
      ADD_FAILURE() << "scale " << s << ": " << o.error->message();
      continue;
    }
    // Laplace's case converges; the strain-anchored one is mostly slack and does not (see below).
    if (target == AnchorTarget::pressure) EXPECT_TRUE(o.relax->converged) << "scale " << s;
    const double eps = mean_strain(*o.relax);
    if (!reference) reference = eps;
    EXPECT_NEAR(eps, *reference, 1e-6 * std::max(1.0, std::abs(*reference))) << "scale " << s;
  }
}

// One strain anchor and no pressure on a fine cylinder: a mostly slack garment (thousands of
// bars at zero) whose KKT multipliers lose rank, so default mode does not converge
// (docs/solver.md, known limits). What must hold even then: finite numbers, the anchor's
// strain kept, every eps >= 0, and the non-convergence said in a warning.
inline void slack_garment_with_one_strain_anchor_is_finite_and_reported(double edge) {
  const auto spec = cylinder(edge);
  Garment g = shells(spec);
  add_anchor_at(g, 0, Vec3(0, spec.radius, spec.height / 2), 0.1, AnchorTarget::strain);
  // 20 iterations show it (at 4 mm each costs about 5 s: every multiplier solve runs to its cap).
  RelaxOptions options;
  options.max_iterations = 20;
  const Outcome o = solve_and_check(g, options);
  ASSERT_FALSE(o.error) << o.error->message();
  const RelaxResult& r = *o.relax;
  ASSERT_TRUE(r.pieces[0].anchors[0].achieved);
  EXPECT_NEAR(*r.pieces[0].anchors[0].achieved, 0.1, 1e-12);
  for (const auto& p : r.pieces) EXPECT_GE(p.metrics.strain_min, 0.0);
  if (!r.converged && !r.stalled) EXPECT_FALSE(r.warnings.empty()) << "an unconverged solve must say so";
}

// `count` strain anchors spread over one piece.
inline void many_anchors_are_handled(double edge, int count) {
  const auto spec = cylinder(edge);
  Garment g = shells(spec);
  const int n = g.pieces[0].mesh.vertex_count();
  ASSERT_GE(n, count) << "mesh too coarse for " << count << " anchors";
  for (int i = 0; i < count; ++i) add_anchor(g, 0, static_cast<int>(static_cast<long>(i) * n / count), 0.05, AnchorTarget::strain);
  const Outcome o = solve_and_check(g);
  if (!o.error) EXPECT_EQ(o.relax->pieces[0].anchors.size(), static_cast<size_t>(count));
}

// Two hemispheres sewn along their whole rims: a closed garment, every boundary edge sewn.
inline void piece_with_every_boundary_sewn_solves(double edge) {
  CapSpec spec;
  spec.radius = 50;
  spec.edge_length = edge;
  const TriangleMesh top = make_hemisphere_cap(spec);
  TriangleMesh bottom = top;
  for (auto& p : bottom.positions)
    if (std::abs(p.z()) > 1e-9) p.z() = -p.z();  // the rim stays bit for bit where it is
  bottom = flipped(bottom);
  Garment g = make_garment({top, bottom});
  int free_edges = 0;
  for (const auto& piece : g.pieces)
    for (auto k : piece.edge_kind) free_edges += k == EdgeKind::free;
  ASSERT_EQ(free_edges, 0) << "every boundary edge must be sewn";
  add_anchor_at(g, 0, Vec3(0, 0, 50), 50.0);
  solve_and_check(g);
}

// The same input twice: the same bits.
inline void rerun_is_bit_identical(double edge) {
  const auto spec = cylinder(edge);
  auto build = [&] {
    Garment g = shells(spec, [&](TriangleMesh m) { return with_noise(m, 0.05 * edge); });
    add_anchor_at(g, 0, Vec3(0, spec.radius, spec.height / 2), 50.0);
    return g;
  };
  for (auto mode : {RelaxMode::standard, RelaxMode::paper}) {
    RelaxOptions options;
    options.mode = mode;
    options.max_iterations = 30;
    const Outcome a = solve_and_check(build(), options), b = solve_and_check(build(), options);
    EXPECT_TRUE(bit_identical(a, b)) << "mode " << to_string(mode);
  }
}

}  // namespace pattern::stress

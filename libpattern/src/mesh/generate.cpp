#include "pattern/mesh/generate.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pattern/error.h"

namespace pattern {
namespace {

constexpr double pi = std::numbers::pi;

void require_positive(double value, const char* name) {
  if (!(value > 0) || !std::isfinite(value))
    throw Error(ErrorCode::bad_usage, std::string("generate: ") + name + " must be a positive number",
                "give it in mm, for example 8");
}

int divisions(double length, double edge_length, int minimum) {
  return std::max(minimum, static_cast<int>(std::lround(length / edge_length)));
}

// Splits the quad a b c d (counter-clockwise seen from outside) along a-c, or along b-d.
void add_quad(TriangleMesh& mesh, int a, int b, int c, int d, bool diagonal_ac) {
  if (diagonal_ac) {
    mesh.triangles.push_back({a, b, c});
    mesh.triangles.push_back({a, c, d});
  } else {
    mesh.triangles.push_back({a, b, d});
    mesh.triangles.push_back({b, c, d});
  }
}

int even_segments(const CylinderSpec& spec) {
  int n = spec.segments > 0 ? spec.segments : divisions(2 * pi * spec.radius, spec.edge_length, 6);
  return n + (n % 2);
}

// Grid of (columns + 1) x (rows + 1) vertices on the cylinder, columns spanning angles
// [first, first + columns] * 2 pi / segments; the last column is a separate copy even when it
// coincides with the first (the caller merges it for a closed tube).
TriangleMesh cylinder_grid(const CylinderSpec& spec, int first, int columns, bool wrap) {
  require_positive(spec.radius, "radius");
  require_positive(spec.height, "height");
  require_positive(spec.edge_length, "edge length");
  const int segments = even_segments(spec);
  const int rows = divisions(spec.height, spec.edge_length, 1);
  const int cols_v = wrap ? columns : columns + 1;  // vertex columns
  TriangleMesh mesh;
  mesh.positions.reserve(static_cast<size_t>(cols_v) * (rows + 1));
  for (int i = 0; i < cols_v; ++i) {
    // Angle 2 pi is written as 0, so that coinciding seam vertices are bit-identical.
    const double angle = 2 * pi * ((first + i) % segments) / segments;
    for (int j = 0; j <= rows; ++j)
      mesh.positions.emplace_back(spec.radius * std::cos(angle), spec.radius * std::sin(angle),
                                  spec.height * j / rows);
  }
  auto id = [&](int i, int j) { return (i % cols_v) * (rows + 1) + j; };
  for (int i = 0; i < columns; ++i)
    for (int j = 0; j < rows; ++j) {
      // Counter-clockwise seen from outside: +angle then +z.
      add_quad(mesh, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1),
               !spec.alternate_diagonals || (first + i + j) % 2 == 0);
    }
  return mesh;
}

// Triangulates the band between two rings of vertex ids, each listed by increasing angle
// (open rings: first and last span the same angular range; closed rings wrap). Triangles are
// oriented counter-clockwise seen from `outside` when `lower` is below `upper`.
void stitch_rings(TriangleMesh& mesh, const std::vector<int>& lower, const std::vector<double>& lower_t,
                  const std::vector<int>& upper, const std::vector<double>& upper_t, bool closed) {
  // Walk both rings by parameter t in [0, 1), advancing the one whose next vertex comes first.
  const int nl = static_cast<int>(lower.size()), nu = static_cast<int>(upper.size());
  const int steps_l = closed ? nl : nl - 1, steps_u = closed ? nu : nu - 1;
  int i = 0, j = 0;
  while (i < steps_l || j < steps_u) {
    const double next_l = i < steps_l ? (i + 1 < nl ? lower_t[i + 1] : 1.0) : 2.0;
    const double next_u = j < steps_u ? (j + 1 < nu ? upper_t[j + 1] : 1.0) : 2.0;
    const int a = lower[i % nl], d = upper[j % nu];
    if (next_l <= next_u) {
      mesh.triangles.push_back({a, lower[(i + 1) % nl], d});
      ++i;
    } else {
      mesh.triangles.push_back({a, upper[(j + 1) % nu], d});
      ++j;
    }
  }
}

}  // namespace

TriangleMesh make_cylinder_tube(const CylinderSpec& spec) {
  return cylinder_grid(spec, 0, even_segments(spec), true);
}

TriangleMesh make_cylinder_cut_open(const CylinderSpec& spec) {
  return cylinder_grid(spec, 0, even_segments(spec), false);
}

std::array<TriangleMesh, 2> make_cylinder_half_shells(const CylinderSpec& spec) {
  const int segments = even_segments(spec);
  return {cylinder_grid(spec, 0, segments / 2, false), cylinder_grid(spec, segments / 2, segments / 2, false)};
}

TriangleMesh make_truncated_cone(const ConeSpec& spec) {
  require_positive(spec.bottom_radius, "bottom radius");
  require_positive(spec.top_radius, "top radius");
  require_positive(spec.height, "height");
  require_positive(spec.edge_length, "edge length");
  const double slant = std::hypot(spec.height, spec.bottom_radius - spec.top_radius);
  const int rows = divisions(slant, spec.edge_length, 1);
  TriangleMesh mesh;
  std::vector<int> previous;
  std::vector<double> previous_t;
  for (int j = 0; j <= rows; ++j) {
    const double s = static_cast<double>(j) / rows;
    const double r = spec.bottom_radius + s * (spec.top_radius - spec.bottom_radius);
    const int n = divisions(2 * pi * r, spec.edge_length, 6);
    const int count = spec.cut_open ? n + 1 : n;
    std::vector<int> ring;
    std::vector<double> ring_t;
    for (int i = 0; i < count; ++i) {
      const double t = static_cast<double>(i) / n, angle = 2 * pi * (i % n) / n;
      ring.push_back(mesh.vertex_count());
      ring_t.push_back(t);
      mesh.positions.emplace_back(r * std::cos(angle), r * std::sin(angle), s * spec.height);
    }
    if (j > 0) stitch_rings(mesh, previous, previous_t, ring, ring_t, !spec.cut_open);
    previous = std::move(ring);
    previous_t = std::move(ring_t);
  }
  return mesh;
}

namespace {

// Rings from the rim (rho = 1) to a single pole vertex (rho = 0), equally spaced in
// rho; each ring has as many vertices as its circumference(rho) holds edges, and
// place(rho, t) maps rho and the angle fraction t to a position.
template <class Circumference, class Place>
TriangleMesh polar_rings(double radial_length, double edge_length, Circumference circumference, Place place) {
  const int rings = divisions(radial_length, edge_length, 1);
  TriangleMesh mesh;
  std::vector<int> previous;
  std::vector<double> previous_t;
  for (int k = rings; k >= 1; --k) {
    const double rho = static_cast<double>(k) / rings;
    const int n = divisions(circumference(rho), edge_length, 6);
    std::vector<int> ring;
    std::vector<double> ring_t;
    for (int i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / n;
      ring.push_back(mesh.vertex_count());
      ring_t.push_back(t);
      mesh.positions.push_back(place(rho, t));
    }
    if (!previous.empty()) stitch_rings(mesh, previous, previous_t, ring, ring_t, true);
    previous = std::move(ring);
    previous_t = std::move(ring_t);
  }
  const int pole = mesh.vertex_count();
  mesh.positions.push_back(place(0.0, 0.0));
  for (size_t i = 0; i < previous.size(); ++i)
    mesh.triangles.push_back({previous[i], previous[(i + 1) % previous.size()], pole});
  return mesh;
}

}  // namespace

TriangleMesh make_hemisphere_cap(const CapSpec& spec) {
  require_positive(spec.radius, "radius");
  require_positive(spec.edge_length, "edge length");
  const double r = spec.radius;
  // rho is the polar angle from the pole as a fraction of pi / 2, so rings are equally spaced
  // in arc length along the meridian.
  return polar_rings(
      0.5 * pi * r, spec.edge_length, [r](double rho) { return 2 * pi * r * std::sin(0.5 * pi * rho); },
      [r](double rho, double t) {
        const double polar = 0.5 * pi * rho, angle = 2 * pi * t;
        return Vec3(r * std::sin(polar) * std::cos(angle), r * std::sin(polar) * std::sin(angle), r * std::cos(polar));
      });
}

TriangleMesh make_flat_disk(const CapSpec& spec) {
  require_positive(spec.radius, "radius");
  require_positive(spec.edge_length, "edge length");
  const double r = spec.radius;
  return polar_rings(
      r, spec.edge_length, [r](double rho) { return 2 * pi * r * rho; },
      [r](double rho, double t) { return Vec3(r * rho * std::cos(2 * pi * t), r * rho * std::sin(2 * pi * t), 0.0); });
}

TriangleMesh make_saddle(const SaddleSpec& spec) {
  require_positive(spec.size, "size");
  require_positive(spec.edge_length, "edge length");
  const int n = divisions(spec.size, spec.edge_length, 1);
  TriangleMesh mesh;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double x = spec.size * (static_cast<double>(i) / n - 0.5), y = spec.size * (static_cast<double>(j) / n - 0.5);
      mesh.positions.emplace_back(x, y, 0.5 * spec.curvature * (x * x - y * y));
    }
  auto id = [n](int i, int j) { return i * (n + 1) + j; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) add_quad(mesh, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1), (i + j) % 2 == 0);
  return mesh;
}

}  // namespace pattern

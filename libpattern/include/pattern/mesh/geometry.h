// Elementary geometry on a TriangleMesh: lengths, angles, normals, areas.
#pragma once

#include <array>
#include <vector>

#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

// #E lengths of the mesh's edges in 3D.
std::vector<double> edge_lengths(const TriangleMesh& mesh, const Topology& topo);

// The corner angle opposite side `a` of a triangle with sides a, b, c, by the law of cosines,
// with the cosine clamped to [-1, 1] so that violated triangle inequalities give 0 or pi.
double angle_from_lengths(double a, double b, double c);

// #F x 3 corner angles of triangles whose side lengths are `lengths` (#E, indexed as topo.edges):
// angles[f][k] is the angle at corner k, opposite edge face_edges[f][k].
std::vector<std::array<double, 3>> corner_angles(const Topology& topo, const std::vector<double>& lengths);

// #V sums of corner angles around each vertex, for the given per-face corner angles.
std::vector<double> angle_sums(const TriangleMesh& mesh, const std::vector<std::array<double, 3>>& angles);

// #F areas of the mesh's triangles in 3D.
std::vector<double> face_areas(const TriangleMesh& mesh);
// The sum of face_areas, in face order.
double total_area(const TriangleMesh& mesh);

// #F unit face normals (zero for zero-area faces).
std::vector<Vec3> face_normals(const TriangleMesh& mesh);

// #V unit vertex normals, each the corner-angle-weighted mean of its faces' normals
// (Thürmer and Wüthrich), which does not depend on how the ring is triangulated.
std::vector<Vec3> vertex_normals(const TriangleMesh& mesh, const Topology& topo);

// Axis-aligned bounding box of the mesh's vertices.
struct Box3 {
  Vec3 min, max;
};
Box3 bounding_box(const TriangleMesh& mesh);

}  // namespace pattern

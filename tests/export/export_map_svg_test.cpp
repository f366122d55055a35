// The garment maps (export_map_svg.h): four views around up, the garment filling each to its
// height, faces coloured by their vertices' mean value and drawn far to near.
#include "pattern/io/export_map_svg.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <regex>
#include <string>

#include "pattern/error.h"
#include "pattern/io/export_mesh.h"
#include "pattern/mesh/generate.h"
#include "support/garment_fixtures.h"

namespace pattern {
namespace {

struct Polygon {
  std::vector<Vec2> points;
  std::string fill;
};

// The polygons of group `view-<k>`, in drawing order.
std::vector<Polygon> polygons_of_view(const std::string& svg, int k) {
  const std::string open = "<g id=\"view-" + std::to_string(k) + "\"";
  const size_t start = svg.find(open);
  EXPECT_NE(start, std::string::npos) << open;
  if (start == std::string::npos) return {};
  const std::string group = svg.substr(start, svg.find("</g>", start) - start);
  std::map<std::string, std::string> fills;  // class to colour, from the style sheet
  static const std::regex rule(R"re(\.(c[0-9]+)\{fill:([^;]+);stroke:([^}]+)\})re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), rule); it != std::sregex_iterator(); ++it) {
    EXPECT_EQ((*it)[2], (*it)[3]);  // the stroke hides the seams between faces
    fills[(*it)[1]] = (*it)[2];
  }
  std::vector<Polygon> out;
  static const std::regex polygon(R"re(<polygon points="([^"]*)" class="([^"]*)")re");
  static const std::regex point(R"(([-0-9.]+),([-0-9.]+))");
  for (auto it = std::sregex_iterator(group.begin(), group.end(), polygon); it != std::sregex_iterator(); ++it) {
    Polygon p;
    EXPECT_TRUE(fills.contains((*it)[2])) << (*it)[2];
    p.fill = fills[(*it)[2]];
    const std::string pts = (*it)[1];
    for (auto q = std::sregex_iterator(pts.begin(), pts.end(), point); q != std::sregex_iterator(); ++q)
      p.points.emplace_back(std::stod((*q)[1]), std::stod((*q)[2]));
    out.push_back(p);
  }
  return out;
}

std::string fill_of(double t) {
  const Rgb c = strain_colour(t);
  return "rgb(" + std::to_string(c.r) + "," + std::to_string(c.g) + "," + std::to_string(c.b) + ")";
}

TEST(map_svg, the_views_look_around_up_from_the_axis_least_aligned_with_it) {
  const auto names = [](const Vec3& up) {
    std::vector<std::string> out;
    for (const MapView& v : map_views(up)) {
      EXPECT_NEAR(v.from.norm(), 1.0, 1e-15);
      EXPECT_NEAR(v.from.dot(up), 0.0, 1e-15);
      out.push_back(v.name);
    }
    return out;
  };
  EXPECT_EQ(names(Vec3::UnitY()), (std::vector<std::string>{"+z", "+x", "-z", "-x"}));  // MakeHuman: front first
  EXPECT_EQ(names(Vec3::UnitZ()), (std::vector<std::string>{"+x", "+y", "-x", "-y"}));
  EXPECT_EQ(map_views(Vec3(1, 1, 0).normalized())[0].name, "+z");
}

// A tube of radius 50 and height 100 standing on z: each view shows a rectangle as high as the
// view (120 mm for 100 mm) and a diameter wide at that scale, the near side drawn over the far
// side, and a uniform value one colour; a piece without values is not drawn.
TEST(map_svg, a_standing_tube_fills_each_view_to_scale_near_side_last) {
  CylinderSpec spec;
  Garment g = testing::make_garment({make_cylinder_tube(spec)});
  const TriangleMesh& mesh = g.pieces[0].mesh;
  std::vector<std::optional<double>> uniform(mesh.vertex_count(), 50.0);
  MapSvgOptions options;
  options.lo = 0.0;
  options.hi = 50.0;
  const std::string svg = garment_map_svg(g, {&uniform}, options);
  for (int k = 0; k < 4; ++k) {
    const std::vector<Polygon> faces = polygons_of_view(svg, k);
    ASSERT_EQ(static_cast<int>(faces.size()), mesh.face_count()) << k;
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (const Polygon& f : faces) {
      EXPECT_EQ(f.fill, fill_of(1.0));
      for (const Vec2& p : f.points) {
        x0 = std::min(x0, p.x());
        x1 = std::max(x1, p.x());
        y0 = std::min(y0, p.y());
        y1 = std::max(y1, p.y());
      }
    }
    EXPECT_NEAR(y1 - y0, options.view_height, 2e-3) << k;
    EXPECT_NEAR(x1 - x0, 2 * spec.radius * options.view_height / spec.height, 2e-3) << k;
  }
  // Blue behind (x < 0), red in front (x > 0), seen from +x: every all-blue face before every
  // all-red one.
  std::vector<std::optional<double>> sides(mesh.vertex_count());
  for (int v = 0; v < mesh.vertex_count(); ++v) sides[v] = mesh.positions[v].x() > 1e-9 ? 50.0 : 0.0;
  const std::vector<Polygon> seen = polygons_of_view(garment_map_svg(g, {&sides}, options), 0);
  int last_blue = -1, first_red = static_cast<int>(seen.size());
  for (int i = 0; i < static_cast<int>(seen.size()); ++i) {
    if (seen[i].fill == fill_of(0.0)) last_blue = i;
    if (seen[i].fill == fill_of(1.0)) first_red = std::min(first_red, i);
  }
  ASSERT_GE(last_blue, 0);
  ASSERT_LT(first_red, static_cast<int>(seen.size()));
  EXPECT_LT(last_blue, first_red);
  EXPECT_TRUE(polygons_of_view(garment_map_svg(g, {nullptr}, options), 0).empty());
  // Not mirrored: seen from +x with z up, +y is on the viewer's right, so the red half (y > 0)
  // lies right of the blue one.
  std::vector<std::optional<double>> halves(mesh.vertex_count());
  for (int v = 0; v < mesh.vertex_count(); ++v) halves[v] = mesh.positions[v].y() > 1e-9 ? 50.0 : 0.0;
  double red_x = 0, blue_x = 0;
  int reds = 0, blues = 0;
  for (const Polygon& f : polygons_of_view(garment_map_svg(g, {&halves}, options), 0)) {
    const double cx = (f.points[0].x() + f.points[1].x() + f.points[2].x()) / 3;
    if (f.fill == fill_of(1.0)) red_x += cx, ++reds;
    if (f.fill == fill_of(0.0)) blue_x += cx, ++blues;
  }
  ASSERT_GT(reds, 0);
  ASSERT_GT(blues, 0);
  EXPECT_GT(red_x / reds, blue_x / blues + 0.5 * options.view_height * spec.radius / spec.height);
}

// A garment with no height along up (a flat disk lying across it) still gives a finite page:
// its widest view spans four view heights, and no number is infinite or not a number.
TEST(map_svg, a_garment_flat_across_up_gives_a_finite_picture) {
  Garment g = testing::make_garment({make_flat_disk({})});
  std::vector<std::optional<double>> values(g.pieces[0].mesh.vertex_count(), 1.0);
  for (const Vec3& up : {Vec3(Vec3::UnitZ()), Vec3(0, 1e-300, 1)}) {
    MapSvgOptions options;
    options.up = up;
    options.hi = 2.0;
    const std::string svg = garment_map_svg(g, {&values}, options);
    EXPECT_EQ(svg.find("nan"), std::string::npos);
    EXPECT_EQ(svg.find("inf"), std::string::npos);
    const std::regex width(R"re(width="([0-9.e+]+)mm")re");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(svg, m, width));
    EXPECT_LT(std::stod(m[1]), 5000.0);
    double x1 = -1e9;
    for (const Polygon& f : polygons_of_view(svg, 0))
      for (const Vec2& p : f.points) x1 = std::max(x1, p.x());
    EXPECT_LT(x1, 10.0 + 4 * options.view_height + 1e-3);
  }
}

// An anchor's ring shows in the views its surface faces, with its label: on a standing tube,
// a mark at +x is seen from +x, not from -x nor edge-on from +y and -y.
TEST(map_svg, a_marker_shows_in_the_views_that_face_it) {
  CylinderSpec spec;
  Garment g = testing::make_garment({make_cylinder_tube(spec)});
  std::vector<std::optional<double>> values(g.pieces[0].mesh.vertex_count(), 1.0);
  MapSvgOptions options;
  options.hi = 2.0;
  options.markers.push_back({Vec3(spec.radius, 0, 50), Vec3::UnitX(), "asked 50 Pa & got <50>"});
  const std::string svg = garment_map_svg(g, {&values}, options);
  const auto rings_in_view = [&](int k) {
    const size_t start = svg.find("<g id=\"view-" + std::to_string(k) + "\"");
    const std::string group = svg.substr(start, svg.find("</g>", start) - start);
    int rings = 0;
    for (size_t at = group.find("<circle class=\"marker\""); at != std::string::npos;
         at = group.find("<circle class=\"marker\"", at + 1))
      ++rings;
    return rings;
  };
  EXPECT_EQ(rings_in_view(0), 1);  // from +x
  EXPECT_EQ(rings_in_view(1), 0);
  EXPECT_EQ(rings_in_view(2), 0);  // from -x: behind
  EXPECT_EQ(rings_in_view(3), 0);
  EXPECT_NE(svg.find("<title>asked 50 Pa &amp; got &lt;50&gt;</title>"), std::string::npos);
  // Where it is drawn: the middle of the view across, half way up.
  const std::regex ring(R"re(<circle class="marker" cx="([0-9.]+)" cy="([0-9.]+)")re");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, ring));
  const double width = 2 * spec.radius * options.view_height / spec.height;
  EXPECT_NEAR(std::stod(m[1]), 10.0 + width / 2, 1e-3);
  EXPECT_NEAR(std::stod(m[2]), 20.0 + options.view_height / 2, 1e-3);
}

// A level of a field over a tube (its height) crosses it in a ring: every segment's ends lie at
// the level, on the surface, and the ring's length is the section's perimeter (a polygon
// inscribed in the circle, so a little shorter); no face gives two segments, and a level
// past the tube gives none.
TEST(map_svg, a_level_of_the_height_rings_a_tube_at_that_height) {
  CylinderSpec spec;
  const TriangleMesh tube = make_cylinder_tube(spec);
  std::vector<double> height(tube.vertex_count());
  for (int v = 0; v < tube.vertex_count(); ++v) height[v] = tube.positions[v].z();
  const auto ring = level_segments(tube, height, 47.0);
  ASSERT_FALSE(ring.empty());
  double length = 0;
  for (const auto& seg : ring) {
    EXPECT_NEAR(seg.a.z(), 47.0, 1e-12);
    EXPECT_NEAR(seg.b.z(), 47.0, 1e-12);
    EXPECT_LE(std::hypot(seg.a.x(), seg.a.y()), spec.radius + 1e-9);
    EXPECT_NEAR(seg.normal.norm(), 1.0, 1e-12);
    length += (seg.b - seg.a).norm();
  }
  const double circumference = 2 * std::acos(-1.0) * spec.radius;
  EXPECT_LT(length, circumference);
  EXPECT_GT(length, 0.98 * circumference);
  EXPECT_LE(ring.size(), static_cast<size_t>(tube.face_count()));
  EXPECT_TRUE(level_segments(tube, height, 500.0).empty());
}

// A pressure region's edge is drawn as a dashed path, with its tooltip, in every view: the
// ring faces each of them somewhere.
TEST(map_svg, an_outline_is_drawn_in_the_views_it_faces) {
  CylinderSpec spec;
  Garment g = testing::make_garment({make_cylinder_tube(spec)});
  std::vector<std::optional<double>> values(g.pieces[0].mesh.vertex_count(), 1.0);
  std::vector<double> height(g.pieces[0].mesh.vertex_count());
  for (int v = 0; v < g.pieces[0].mesh.vertex_count(); ++v) height[v] = g.pieces[0].mesh.positions[v].z();
  MapSvgOptions options;
  options.hi = 2.0;
  options.outlines.push_back({level_segments(g.pieces[0].mesh, height, 47.0), "region calf"});
  const std::string svg = garment_map_svg(g, {&values}, options);
  for (int k = 0; k < 4; ++k) {
    const size_t start = svg.find("<g id=\"view-" + std::to_string(k) + "\"");
    const std::string group = svg.substr(start, svg.find("</g>", start) - start);
    EXPECT_NE(group.find("<path class=\"outline\""), std::string::npos) << "view " << k;
    EXPECT_NE(group.find("<title>region calf</title>"), std::string::npos) << "view " << k;
  }
}

// A face with an undefined vertex is grey, a value outside the range is clamped to the ramp's
// end, and no "nan" reaches the file; the legend gives both units.
TEST(map_svg, undefined_is_grey_and_the_legend_gives_both_units) {
  Garment g = testing::make_garment({make_flat_disk({})});
  const TriangleMesh& mesh = g.pieces[0].mesh;
  std::vector<std::optional<double>> values(mesh.vertex_count(), 500.0);
  values[mesh.triangles[0][0]].reset();
  MapSvgOptions options;
  options.lo = 0.0;
  options.hi = 133.322;
  options.also_unit = "mmHg";
  options.also_per = 133.322;
  const std::string svg = garment_map_svg(g, {&values}, options);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  int grey = 0, red = 0;
  for (const Polygon& f : polygons_of_view(svg, 0)) {
    grey += f.fill == "rgb(160,160,160)";
    red += f.fill == fill_of(1.0);
  }
  EXPECT_GE(grey, 1);
  EXPECT_EQ(grey + red, mesh.face_count());
  EXPECT_NE(svg.find("133.3 (1.00 mmHg)"), std::string::npos);
  EXPECT_THROW(garment_map_svg(g, {}, options), Error);
}

}  // namespace
}  // namespace pattern

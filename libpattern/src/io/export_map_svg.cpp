#include "pattern/io/export_map_svg.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <vector>

#include "io/svg_text.h"
#include "pattern/error.h"
#include "pattern/format.h"
#include "pattern/io/export_mesh.h"
#include "pattern/io/export_svg.h"

namespace pattern {
namespace {

// A picture, not a cut file: 3 decimals of a mm are finer than any screen or printer.
std::string num(double v) { return format_fixed(v, 3); }

std::string legend_number(double v, int decimals) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;  // no "-0.0"
  return format_fixed(v, decimals);
}

std::string axis_name(const Vec3& d) {
  static const char* names[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k)
    if (std::abs(std::abs(d[k]) - 1.0) < 1e-12) return std::string(d[k] > 0 ? "+" : "-") + names[k];
  char buffer[80];
  std::snprintf(buffer, sizeof buffer, "[%.2f, %.2f, %.2f]", d.x(), d.y(), d.z());
  return buffer;
}

struct DrawnFace {
  double depth;
  int piece, face;
  std::array<Vec2, 3> corners;  // page mm, y down
};

}  // namespace

std::vector<MapOutline::Segment> level_segments(const TriangleMesh& mesh, const std::vector<double>& values, double level) {
  if (static_cast<int>(values.size()) != mesh.vertex_count())
    throw Error(ErrorCode::internal, "level_segments: one value per vertex expected", "report this as a bug");
  std::vector<MapOutline::Segment> out;
  for (const auto& t : mesh.triangles) {
    std::array<Vec3, 2> ends;
    int found = 0;
    for (int c = 0; c < 3 && found < 2; ++c) {
      const int i = t[c], j = t[(c + 1) % 3];
      const bool above_i = values[i] >= level, above_j = values[j] >= level;
      if (above_i == above_j) continue;
      const double s = (level - values[i]) / (values[j] - values[i]);
      ends[found++] = mesh.positions[i] + s * (mesh.positions[j] - mesh.positions[i]);
    }
    if (found < 2) continue;
    const Vec3 n = (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
    if (!(n.norm() > 0) || !ends[0].allFinite() || !ends[1].allFinite()) continue;
    out.push_back({ends[0], ends[1], n.normalized()});
  }
  return out;
}

std::vector<MapView> map_views(const Vec3& given_up) {
  const Vec3 up = given_up.normalized();
  // The axis least aligned with up, z first on a tie, made perpendicular to it.
  Vec3 first = Vec3::UnitZ();
  for (const Vec3& axis : {Vec3(Vec3::UnitX()), Vec3(Vec3::UnitY())})
    if (std::abs(axis.dot(up)) < std::abs(first.dot(up))) first = axis;
  first = (first - first.dot(up) * up).normalized();
  const Vec3 second = up.cross(first);
  // Directions 90 degrees apart, turning from the first towards up x first (right-handed about up).
  const std::array<Vec3, 4> from = {first, second, -first, -second};
  std::vector<MapView> views;
  for (const Vec3& d : from) views.push_back({d, axis_name(d)});
  return views;
}

std::string garment_map_svg(const Garment& garment, const std::vector<const std::vector<std::optional<double>>*>& values,
                            const MapSvgOptions& options) {
  const int np = static_cast<int>(garment.pieces.size());
  if (static_cast<int>(values.size()) != np)
    throw Error(ErrorCode::internal, "garment_map_svg: one list of values per piece expected", "report this as a bug");
  for (int p = 0; p < np; ++p)
    if (values[p] && static_cast<int>(values[p]->size()) != garment.pieces[p].mesh.vertex_count())
      throw Error(ErrorCode::internal, garment.pieces[p].name + ": garment_map_svg: one value per vertex expected",
                  "report this as a bug");
  const Vec3 up = options.up.normalized();
  const std::vector<MapView> views = map_views(up);

  // The garment's extent along up, and per view across it, over the faces drawn.
  double low = std::numeric_limits<double>::infinity(), high = -low;
  std::vector<double> left(views.size(), low), right(views.size(), -low);
  for (int p = 0; p < np; ++p) {
    if (!values[p]) continue;
    const TriangleMesh& mesh = garment.pieces[p].mesh;
    for (const auto& t : mesh.triangles)
      for (const int v : t) {
        const Vec3& x = mesh.positions[v];
        low = std::min(low, up.dot(x));
        high = std::max(high, up.dot(x));
        for (size_t k = 0; k < views.size(); ++k) {
          const double across = up.cross(views[k].from).dot(x);
          left[k] = std::min(left[k], across);
          right[k] = std::max(right[k], across);
        }
      }
  }
  const bool empty = !(high >= low);
  // A garment flat across up (a panel lying in the plane of the views' directions) has no
  // height to scale to: its widest view then spans four view heights.
  double widest = 0.0;
  for (size_t k = 0; k < views.size(); ++k) widest = std::max(widest, empty ? 0.0 : right[k] - left[k]);
  const double extent = std::max(empty ? 0.0 : high - low, widest / 4);
  const double scale = extent > 0 && std::isfinite(extent) ? options.view_height / extent : 1.0;
  const double margin = 10.0, gap = 12.0, title_height = 10.0, label_height = 6.0, legend_height = 22.0;
  std::vector<double> view_x(views.size(), margin);
  double x = margin;
  for (size_t k = 0; k < views.size(); ++k) {
    view_x[k] = x;
    x += (empty ? 0.0 : (right[k] - left[k]) * scale) + gap;
  }
  const double width = std::max(x - gap + margin, 200.0);  // room for the title and the key
  const double top = margin + title_height;
  const double height = top + options.view_height + label_height + legend_height + margin;

  std::string out = svg_header(width, height, options.title);
  out += "<text x=\"" + num(margin) + "\" y=\"" + num(margin + 5) +
         "\" font-family=\"sans-serif\" font-size=\"5\" fill=\"black\">" + xml_escape(options.title) + "</text>\n";
  const double span = options.hi - options.lo;
  // One class per colour, in the order the colours first appear: a polygon then names its
  // class, not its fill and stroke (the tights' maps: a third smaller).
  std::map<std::string, int> class_of;
  std::vector<const std::string*> colours;
  std::string drawn;
  for (size_t k = 0; k < views.size(); ++k) {
    const Vec3 w = views[k].from, r = up.cross(w);
    std::vector<DrawnFace> faces;
    for (int p = 0; p < np; ++p) {
      if (!values[p]) continue;
      const TriangleMesh& mesh = garment.pieces[p].mesh;
      for (int f = 0; f < mesh.face_count(); ++f) {
        DrawnFace d{0.0, p, f, {}};
        for (int c = 0; c < 3; ++c) {
          const Vec3& q = mesh.positions[mesh.triangles[f][c]];
          d.depth += w.dot(q) / 3.0;
          d.corners[c] = Vec2(view_x[k] + (r.dot(q) - left[k]) * scale, top + (high - up.dot(q)) * scale);
        }
        faces.push_back(d);
      }
    }
    // Far to near; ties by piece and face, so that the file is the same from run to run.
    std::sort(faces.begin(), faces.end(), [](const DrawnFace& a, const DrawnFace& b) {
      if (a.depth != b.depth) return a.depth < b.depth;
      return a.piece != b.piece ? a.piece < b.piece : a.face < b.face;
    });
    drawn += "<g id=\"view-" + std::to_string(k) + "\" stroke-width=\"0.05\" stroke-linejoin=\"round\">\n";
    for (const DrawnFace& d : faces) {
      const auto& t = garment.pieces[d.piece].mesh.triangles[d.face];
      const auto& vals = *values[d.piece];
      std::string colour = "rgb(160,160,160)";
      if (vals[t[0]] && vals[t[1]] && vals[t[2]]) {
        const double mean = (*vals[t[0]] + *vals[t[1]] + *vals[t[2]]) / 3.0;
        if (std::isfinite(mean)) colour = rgb(strain_colour(span > 0 ? (mean - options.lo) / span : 0.5));
      }
      const auto [at, added] = class_of.emplace(colour, static_cast<int>(colours.size()));
      if (added) colours.push_back(&at->first);
      drawn += "<polygon points=\"" + num(d.corners[0].x()) + "," + num(d.corners[0].y()) + " " +
               num(d.corners[1].x()) + "," + num(d.corners[1].y()) + " " + num(d.corners[2].x()) + "," +
               num(d.corners[2].y()) + "\" class=\"c" + std::to_string(at->second) + "\"/>\n";
    }
    for (const MapOutline& o : options.outlines) {
      std::string path;
      for (const auto& seg : o.segments) {
        if (!(seg.normal.dot(w) > 0)) continue;
        const auto page = [&](const Vec3& q) {
          return Vec2(view_x[k] + (r.dot(q) - left[k]) * scale, top + (high - up.dot(q)) * scale);
        };
        const Vec2 a = page(seg.a), b = page(seg.b);
        path += "M" + num(a.x()) + " " + num(a.y()) + "L" + num(b.x()) + " " + num(b.y());
      }
      if (path.empty()) continue;
      drawn += "<path class=\"outline\" d=\"" + path +
               "\" fill=\"none\" stroke=\"black\" stroke-width=\"0.3\" stroke-dasharray=\"1 0.6\"><title>" +
               xml_escape(o.label) + "</title></path>\n";
    }
    for (const MapMarker& m : options.markers) {
      // Facing the viewer by more than a glance: at the silhouette (a normal about 80 degrees
      // or more from the view) a ring would sit on the outline, half over nothing.
      if (!(m.normal.dot(w) > 0.2) || !m.position.allFinite()) continue;
      const Vec2 at(view_x[k] + (r.dot(m.position) - left[k]) * scale, top + (high - up.dot(m.position)) * scale);
      drawn += "<circle class=\"marker\" cx=\"" + num(at.x()) + "\" cy=\"" + num(at.y()) +
               "\" r=\"1.5\" fill=\"none\" stroke=\"black\" stroke-width=\"0.5\"><title>" + xml_escape(m.label) +
               "</title></circle>\n";
    }
    drawn += "</g>\n<text x=\"" + num(view_x[k]) + "\" y=\"" + num(top + options.view_height + 5) +
           "\" font-family=\"sans-serif\" font-size=\"3.5\" fill=\"black\">seen from " + xml_escape(views[k].name) +
           "</text>\n";
  }
  out += "<style>\n";
  for (size_t c = 0; c < colours.size(); ++c)
    out += ".c" + std::to_string(c) + "{fill:" + *colours[c] + ";stroke:" + *colours[c] + "}\n";
  out += "</style>\n" + drawn;

  // Legend: the ramp, its ends and middle in both units, and grey for undefined.
  const double lx = margin, ly = top + options.view_height + label_height + 2, lw = std::min(160.0, width - 2 * margin),
               lh = 6.0;
  out += ramp_legend_start(lx, ly, lw, lh, "map-ramp");
  const auto label = [&](double v) {
    std::string text = legend_number(v, options.decimals);
    if (!options.also_unit.empty())
      text += " (" + legend_number(v / options.also_per, options.decimals + 1) + " " + options.also_unit + ")";
    return xml_escape(text);
  };
  const double ty = ly + lh + 4.5;
  out += "<text x=\"" + num(lx) + "\" y=\"" + num(ty) + "\" text-anchor=\"start\">" + label(options.lo) + "</text>\n";
  out += "<text x=\"" + num(lx + lw / 2) + "\" y=\"" + num(ty) + "\" text-anchor=\"middle\">" +
         label(0.5 * (options.lo + options.hi)) + "</text>\n";
  out += "<text x=\"" + num(lx + lw) + "\" y=\"" + num(ty) + "\" text-anchor=\"end\">" + label(options.hi) + "</text>\n";
  out += "<text x=\"" + num(lx) + "\" y=\"" + num(ty + 5) + "\" text-anchor=\"start\">" + xml_escape(options.quantity) +
         " (face mean; beyond the ends, their colours; grey: undefined); not to scale</text>\n</g>\n</svg>\n";
  return out;
}

}  // namespace pattern

#include "pattern/io/export_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "pattern/format.h"
#include "pattern/io/export_mesh.h"
#include "pattern/io/output_dir.h"
#include "io/svg_text.h"

namespace pattern {
namespace {

std::string fp(double v) { return full_precision(v); }

// Page coordinates: x to the right, y down, origin at the top-left of the margin box.
struct Page {
  Vec2 lo, hi;
  double margin;
  double x(const Vec2& p) const { return p.x() - lo.x() + margin; }
  double y(const Vec2& p) const { return hi.y() - p.y() + margin; }
  std::string point(const Vec2& p) const { return fp(x(p)) + "," + fp(y(p)); }
};

std::string points_attr(const Page& page, const std::vector<Vec2>& points) {
  std::string out;
  for (const auto& p : points) {
    if (!out.empty()) out += ' ';
    out += page.point(p);
  }
  return out;
}


std::string percent(double strain) { return format_percent(strain, 2); }


}  // namespace

std::string rgb(const Rgb& c) {
  return "rgb(" + std::to_string(c.r) + "," + std::to_string(c.g) + "," + std::to_string(c.b) + ")";
}

std::string svg_header(double width, double height, const std::string& title) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + fp(width) +
         "mm\" height=\"" + fp(height) + "mm\" viewBox=\"0 0 " + fp(width) + " " + fp(height) + "\">\n<title>" +
         xml_escape(title) + "</title>\n<rect x=\"0\" y=\"0\" width=\"" + fp(width) + "\" height=\"" + fp(height) +
         "\" fill=\"white\"/>\n";
}

std::string ramp_legend_start(double x, double y, double width, double height, const std::string& id) {
  std::string out = "<defs><linearGradient id=\"" + id + "\" x1=\"0\" y1=\"0\" x2=\"1\" y2=\"0\">\n";
  for (int k = 0; k <= 8; ++k)
    out += "<stop offset=\"" + fp(k / 8.0) + "\" stop-color=\"" + rgb(strain_colour(k / 8.0)) + "\"/>\n";
  out += "</linearGradient></defs>\n<g id=\"legend\" font-family=\"sans-serif\" font-size=\"3.5\" fill=\"black\">\n";
  out += "<rect x=\"" + fp(x) + "\" y=\"" + fp(y) + "\" width=\"" + fp(width) + "\" height=\"" + fp(height) +
         "\" fill=\"url(#" + id + ")\" stroke=\"black\" stroke-width=\"0.2\"/>\n";
  return out;
}

std::string xml_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string pattern_svg(const Garment& garment, int piece_index, const std::vector<Vec2>& flat,
                        const std::vector<double>& strains, const SvgOptions& options) {
  const Piece& piece = garment.pieces[piece_index];
  const Topology& topo = piece.topology;
  const PatternOutline outline = pattern_outline(garment, piece_index, flat, options.outline);
  const double legend_height = 28.0;
  const Page page{outline.lo, outline.hi, options.margin};
  const double width = std::max(outline.hi.x() - outline.lo.x() + 2 * options.margin, 120.0);
  const double drawing_height = outline.hi.y() - outline.lo.y() + 2 * options.margin;
  const double height = drawing_height + legend_height;

  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double s : strains) {
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  if (!std::isfinite(lo)) lo = hi = 0.0;
  if (options.strain_min) lo = *options.strain_min;
  if (options.strain_max) hi = *options.strain_max;
  const double span = hi - lo;

  std::string out = svg_header(width, height, piece.name);
  // Faces by strain: the mean of their three bars. A hairline stroke of the same colour hides
  // the seams between neighbouring polygons.
  out += "<g id=\"strain\" stroke-width=\"0.05\">\n";
  for (int f = 0; f < piece.mesh.face_count(); ++f) {
    const auto& t = piece.mesh.triangles[f];
    const auto& fe = topo.face_edges[f];
    const double s = (strains[fe[0]] + strains[fe[1]] + strains[fe[2]]) / 3.0;
    const std::string colour = rgb(strain_colour(span > 0 ? (s - lo) / span : 0.5));
    out += "<polygon points=\"" + points_attr(page, {flat[t[0]], flat[t[1]], flat[t[2]]}) + "\" fill=\"" + colour +
           "\" stroke=\"" + colour + "\"/>\n";
  }
  out += "</g>\n";

  // Cut line (solid black); the sew line in grey when a seam allowance separates them.
  out += "<g id=\"cut-line\" fill=\"none\" stroke=\"black\" stroke-width=\"0.5\">\n";
  for (const auto& loop : outline.cut_line) out += "<polygon points=\"" + points_attr(page, loop.points) + "\"/>\n";
  out += "</g>\n";
  if (options.outline.seam_allowance > 0) {
    out += "<g id=\"sew-line\" fill=\"none\" stroke=\"#555555\" stroke-width=\"0.3\" stroke-dasharray=\"1 1\">\n";
    for (const auto& loop : outline.sew_line) out += "<polygon points=\"" + points_attr(page, loop.points) + "\"/>\n";
    out += "</g>\n";
  }
  // Free edges: solid black over the sew line, so they read as openings (cuffs, hems).
  out += "<g id=\"free-edges\" fill=\"none\" stroke=\"black\" stroke-width=\"0.9\">\n";
  for (int e = 0; e < topo.edge_count(); ++e)
    if (topo.is_boundary_edge(e) && (piece.edge_kind.empty() || piece.edge_kind[e] == EdgeKind::free))
      out += "<polyline points=\"" + points_attr(page, {flat[topo.edges[e][0]], flat[topo.edges[e][1]]}) + "\"/>\n";
  out += "</g>\n";
  // Sewn edges: dashed blue, labelled with the seam they sew to.
  out += "<g id=\"seams\" fill=\"none\" stroke=\"#1f4fbf\" stroke-width=\"0.9\" stroke-dasharray=\"4 2\">\n";
  for (const auto& run : outline.seams)
    out += "<polyline data-seam=\"" + xml_escape(run.seam) + "\" points=\"" + points_attr(page, run.points) + "\"/>\n";
  out += "</g>\n<g id=\"seam-labels\" font-family=\"sans-serif\" font-size=\"3.5\" fill=\"#1f4fbf\" "
         "text-anchor=\"middle\" dominant-baseline=\"middle\">\n";
  for (const auto& run : outline.seams) {
    double degrees = -run.label_angle * 180.0 / std::numbers::pi;  // page y points down
    if (degrees > 90) degrees -= 180;
    if (degrees < -90) degrees += 180;
    out += "<text x=\"" + fp(page.x(run.label_at)) + "\" y=\"" + fp(page.y(run.label_at)) + "\" transform=\"rotate(" +
           fp(degrees) + " " + fp(page.x(run.label_at)) + " " + fp(page.y(run.label_at)) + ")\">" +
           xml_escape(run.label) + "</text>\n";
  }
  out += "</g>\n<g id=\"notches\" stroke=\"black\" stroke-width=\"0.6\">\n";
  for (const auto& n : outline.notches)
    out += "<line x1=\"" + fp(page.x(n.from)) + "\" y1=\"" + fp(page.y(n.from)) + "\" x2=\"" + fp(page.x(n.to)) +
           "\" y2=\"" + fp(page.y(n.to)) + "\"/>\n";
  out += "</g>\n";

  // Name at the centroid, 8 mm high, less on a piece too small for it.
  const double name_size = name_height(outline, piece.name);
  out += "<g id=\"name\" font-family=\"sans-serif\" text-anchor=\"middle\" fill=\"black\">\n<text x=\"" +
         fp(page.x(outline.name_at)) + "\" y=\"" + fp(page.y(outline.name_at)) + "\" font-size=\"" + fp(name_size) + "\">" +
         xml_escape(piece.name) + "</text>\n";
  if (!options.note.empty())
    out += "<text x=\"" + fp(page.x(outline.name_at)) + "\" y=\"" + fp(page.y(outline.name_at) + 6) +
           "\" font-size=\"3.5\">" + xml_escape(options.note) + "</text>\n";
  out += "</g>\n";

  // Legend: the ramp from lo to hi, under the drawing.
  const double lx = options.margin, ly = drawing_height + 4, lw = std::min(100.0, width - 2 * options.margin), lh = 6;
  out += ramp_legend_start(lx, ly, lw, lh, "strain-ramp");
  const double ty = ly + lh + 4.5;
  out += "<text x=\"" + fp(lx) + "\" y=\"" + fp(ty) + "\" text-anchor=\"start\">" + percent(lo) + "</text>\n";
  out += "<text x=\"" + fp(lx + lw / 2) + "\" y=\"" + fp(ty) + "\" text-anchor=\"middle\">" + percent(0.5 * (lo + hi)) +
         "</text>\n";
  out += "<text x=\"" + fp(lx + lw) + "\" y=\"" + fp(ty) + "\" text-anchor=\"end\">" + percent(hi) + "</text>\n";
  // Two lines, so that the key fits the narrowest page (120 mm) at 3.5 mm.
  out += "<text x=\"" + fp(lx) + "\" y=\"" + fp(ty + 5) + "\" text-anchor=\"start\">strain per bar (face mean); " +
         "dashed blue: sewn;</text>\n<text x=\"" + fp(lx) + "\" y=\"" + fp(ty + 9.5) +
         "\" text-anchor=\"start\">black: cut line; scale 1:1, mm</text>\n</g>\n</svg>\n";
  return out;
}

std::vector<Vec2> fit_rigidly(const TriangleMesh& mesh, const std::vector<Vec2>& reference, const std::vector<Vec2>& moving) {
  std::vector<char> used(mesh.positions.size(), 0);
  for (const auto& t : mesh.triangles)
    for (int v : t) used[v] = 1;
  Vec2 cr = Vec2::Zero(), cm = Vec2::Zero();
  int n = 0;
  for (size_t v = 0; v < used.size(); ++v)
    if (used[v]) {
      cr += reference[v];
      cm += moving[v];
      ++n;
    }
  if (n == 0) return moving;
  cr /= n;
  cm /= n;
  double dot = 0.0, cross = 0.0;
  for (size_t v = 0; v < used.size(); ++v)
    if (used[v]) {
      const Vec2 a = moving[v] - cm, b = reference[v] - cr;
      dot += a.dot(b);
      cross += a.x() * b.y() - a.y() * b.x();
    }
  const double angle = std::atan2(cross, dot), c = std::cos(angle), s = std::sin(angle);
  std::vector<Vec2> out(moving.size());
  for (size_t v = 0; v < moving.size(); ++v) {
    const Vec2 a = moving[v] - cm;
    out[v] = cr + Vec2(c * a.x() - s * a.y(), s * a.x() + c * a.y());
  }
  return out;
}

std::string overlay_svg(const Garment& garment, int piece_index, const std::vector<OverlayLayout>& layouts, double margin) {
  const Piece& piece = garment.pieces[piece_index];
  static const char* colours[] = {"#000000", "#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#8c564b"};
  std::vector<std::vector<Vec2>> fitted;
  for (size_t i = 0; i < layouts.size(); ++i)
    fitted.push_back(i == 0 ? *layouts[0].positions : fit_rigidly(piece.mesh, *layouts[0].positions, *layouts[i].positions));
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& f : fitted)
    for (const auto& loop : piece.topology.boundary_loops)
      for (int v : loop) {
        lo = lo.cwiseMin(f[v]);
        hi = hi.cwiseMax(f[v]);
      }
  if (!std::isfinite(lo.x())) lo = hi = Vec2::Zero();
  const Page page{lo, hi, margin};
  const double legend = 8.0 + 5.0 * static_cast<double>(layouts.size());
  const double width = std::max(hi.x() - lo.x() + 2 * margin, 100.0), height = hi.y() - lo.y() + 2 * margin + legend;
  std::string out = svg_header(width, height, piece.name + ": patterns overlaid");
  for (size_t i = 0; i < fitted.size(); ++i) {
    const std::string colour = colours[i % 6];
    out += "<g id=\"" + xml_escape(layouts[i].name) + "\" fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"" +
           (i == 0 ? std::string("0.8") : std::string("0.5")) + "\">\n";
    for (const auto& loop : piece.topology.boundary_loops) {
      std::vector<Vec2> points;
      for (int v : loop) points.push_back(fitted[i][v]);
      out += "<polygon points=\"" + points_attr(page, points) + "\"/>\n";
    }
    out += "</g>\n";
  }
  out += "<g id=\"legend\" font-family=\"sans-serif\" font-size=\"4\">\n";
  const double y0 = hi.y() - lo.y() + 2 * margin + 4;
  for (size_t i = 0; i < layouts.size(); ++i) {
    const double y = y0 + 5.0 * static_cast<double>(i);
    out += "<line x1=\"" + fp(margin) + "\" y1=\"" + fp(y - 1.3) + "\" x2=\"" + fp(margin + 10) + "\" y2=\"" + fp(y - 1.3) +
           "\" stroke=\"" + colours[i % 6] + "\" stroke-width=\"0.8\"/>\n<text x=\"" + fp(margin + 13) + "\" y=\"" + fp(y) +
           "\">" + xml_escape(layouts[i].name) + "</text>\n";
  }
  out += "<text x=\"" + fp(margin + 40) + "\" y=\"" + fp(y0) + "\">" + xml_escape(piece.name) +
         ": each layout rigidly fitted onto " + xml_escape(layouts.empty() ? "" : layouts[0].name) + ", mm</text>\n</g>\n</svg>\n";
  return out;
}

}  // namespace pattern

#include "pattern/io/export_dxf.h"

#include <set>

#include "pattern/io/output_dir.h"

namespace pattern {
namespace {

// One group code and value per pair of lines, as DXF wants.
struct Writer {
  std::string out;
  void put(int code, const std::string& value) {
    out += std::to_string(code);
    out += '\n';
    out += value;
    out += '\n';
  }
  void put(int code, int value) { put(code, std::to_string(value)); }
  void num(int code, double value) { put(code, full_precision(value)); }
  void point(const Vec2& p, int base = 10) {
    num(base, p.x());
    num(base + 10, p.y());
    num(base + 20, 0.0);
  }
  void polyline(const std::string& layer, const std::vector<Vec2>& points, bool closed) {
    put(0, "POLYLINE");
    put(8, layer);
    put(66, 1);
    point(Vec2::Zero());
    put(70, closed ? 1 : 0);
    for (const auto& p : points) {
      put(0, "VERTEX");
      put(8, layer);
      point(p);
    }
    put(0, "SEQEND");
    put(8, layer);
  }
  void line(const std::string& layer, const Vec2& a, const Vec2& b) {
    put(0, "LINE");
    put(8, layer);
    point(a);
    point(b, 11);
  }
  void text(const std::string& layer, const Vec2& at, double height, const std::string& value, double degrees = 0.0) {
    put(0, "TEXT");
    put(8, layer);
    point(at);
    num(40, height);
    put(1, value);
    if (degrees != 0.0) num(50, degrees);
  }
};

std::string one_line(const std::string& text) {
  std::string out;
  for (char c : text) out += (c == '\n' || c == '\r') ? ' ' : c;
  return out;
}

}  // namespace

std::string dxf_block_name(const std::string& name) {
  static const std::string forbidden = "<>/\\\":;?*|=`,";
  std::string out;
  for (unsigned char c : name) out += (c <= ' ' || forbidden.find(static_cast<char>(c)) != std::string::npos) ? '_' : static_cast<char>(c);
  return out.empty() ? "piece" : out;
}

std::string pattern_dxf(const Garment& garment, const std::vector<DxfPiece>& pieces, const DxfOptions& options) {
  Writer w;
  w.put(999, "libpattern flat patterns, ASTM D6673 / AAMA layers, units mm");
  w.put(0, "SECTION");
  w.put(2, "HEADER");
  w.put(9, "$ACADVER");
  w.put(1, "AC1009");
  w.put(9, "$INSUNITS");
  w.put(70, 4);  // millimetres
  w.put(9, "$MEASUREMENT");
  w.put(70, 1);  // metric
  w.put(0, "ENDSEC");

  struct Layer {
    const char* name;
    int colour;
  };
  static const Layer layers[] = {{"0", 7}, {"1", 7}, {"4", 1}, {"14", 5}, {"15", 3}};
  w.put(0, "SECTION");
  w.put(2, "TABLES");
  w.put(0, "TABLE");
  w.put(2, "LTYPE");
  w.put(70, 1);
  w.put(0, "LTYPE");
  w.put(2, "CONTINUOUS");
  w.put(70, 0);
  w.put(3, "Solid line");
  w.put(72, 65);
  w.put(73, 0);
  w.num(40, 0.0);
  w.put(0, "ENDTAB");
  w.put(0, "TABLE");
  w.put(2, "LAYER");
  w.put(70, static_cast<int>(std::size(layers)));
  for (const auto& layer : layers) {
    w.put(0, "LAYER");
    w.put(2, layer.name);
    w.put(70, 0);
    w.put(62, layer.colour);
    w.put(6, "CONTINUOUS");
  }
  w.put(0, "ENDTAB");
  w.put(0, "ENDSEC");

  // Blocks, one per piece, in pattern coordinates; unique names.
  std::vector<std::string> names;
  std::set<std::string> taken;
  std::vector<PatternOutline> outlines;
  for (const auto& dp : pieces) {
    std::string name = dxf_block_name(garment.pieces[dp.piece].name);
    for (int k = 2; taken.count(name); ++k) name = dxf_block_name(garment.pieces[dp.piece].name) + "_" + std::to_string(k);
    taken.insert(name);
    names.push_back(name);
    outlines.push_back(pattern_outline(garment, dp.piece, *dp.flat, options.outline));
  }
  w.put(0, "SECTION");
  w.put(2, "BLOCKS");
  for (size_t i = 0; i < pieces.size(); ++i) {
    const PatternOutline& o = outlines[i];
    w.put(0, "BLOCK");
    w.put(8, "0");
    w.put(2, names[i]);
    w.put(70, 0);
    w.point(Vec2::Zero());
    w.put(3, names[i]);
    w.put(1, "");
    for (const auto& loop : o.cut_line) w.polyline("1", loop.points, true);
    if (options.outline.seam_allowance > 0)
      for (const auto& loop : o.sew_line) w.polyline("14", loop.points, true);
    for (const auto& run : o.seams) {
      w.polyline("14", run.points, false);
      w.text("15", run.label_at, 3.5, one_line(run.label), run.label_angle * 57.295779513082323);
    }
    for (const auto& n : o.notches) w.line("4", n.from, n.to);
    const std::string name = "Piece Name: " + one_line(garment.pieces[pieces[i].piece].name);
    w.text("1", o.name_at, name_height(o, name), name);
    w.put(0, "ENDBLK");
    w.put(8, "0");
  }
  w.put(0, "ENDSEC");

  // Inserts side by side along x, each block's box starting at the running x.
  w.put(0, "SECTION");
  w.put(2, "ENTITIES");
  double x = 0.0;
  for (size_t i = 0; i < pieces.size(); ++i) {
    const PatternOutline& o = outlines[i];
    w.put(0, "INSERT");
    w.put(8, "0");
    w.put(2, names[i]);
    w.point(Vec2(x - o.lo.x(), -o.lo.y()));
    x += o.hi.x() - o.lo.x() + options.gap;
  }
  w.put(0, "ENDSEC");
  w.put(0, "EOF");
  return w.out;
}

}  // namespace pattern

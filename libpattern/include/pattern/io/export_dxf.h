// A DXF of the garment's patterns in the ASTM D6673 / AAMA style that garment CAD imports:
// AutoCAD R12 ASCII, mm, one BLOCK per piece inserted side by side, with the AAMA layers
//   1  boundary (the cut line) as a closed POLYLINE, and the piece system text "Piece Name: ..."
//   4  notches, as LINEs from the sew line inward
//   14 sew lines: the sewn runs (and the whole sew line when a seam allowance is given)
//   15 annotation text: the name of the seam each run sews to
#pragma once

#include <string>
#include <vector>

#include "pattern/garment.h"
#include "pattern/io/export_outline.h"

namespace pattern {

struct DxfPiece {
  int piece = -1;                           // index into garment.pieces
  const std::vector<Vec2>* flat = nullptr;  // #V of that piece
};

struct DxfOptions {
  OutlineOptions outline;
  double gap = 20.0;  // mm between the inserted pieces, laid along x
};

std::string pattern_dxf(const Garment& garment, const std::vector<DxfPiece>& pieces, const DxfOptions& options = {});

// A block name from a piece name: characters DXF forbids in names (<>/\":;?*|=`, spaces and
// control characters) become '_'; an empty name becomes "piece".
std::string dxf_block_name(const std::string& piece_name);

}  // namespace pattern

// Which vertices a pressure region (garment.h) holds, for the solve's region rows and for the
// pressure map's figures alike, so that the mean the solve asks is the mean the map measures.
#pragma once

#include <cstdint>
#include <vector>

#include "pattern/garment.h"

namespace pattern {

// #V: 1 where the pressure map counts the vertex: it has an edge and lies on no free edge (on
// no boundary edge where the piece has no edge kinds). At an opening (a cuff, a hem) the ring
// is open and the membrane's normal load is not a pressure the body feels alike; sewn boundary
// vertices count, being inside the garment on the body.
std::vector<std::uint8_t> pressure_map_vertices(const Piece& piece);

// [piece][vertex]: 1 where the map counts the vertex and `region` contains its position.
std::vector<std::vector<std::uint8_t>> region_vertices(const Garment& garment, const PressureRegion& region);

}  // namespace pattern

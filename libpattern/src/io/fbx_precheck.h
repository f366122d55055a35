// A check made before assimp 5.2.4 reads a binary FBX file. Its parser sizes the buffer of a
// zlib-compressed array from the count the array declares (4 or 8 bytes a value, up to 4 GB)
// and fills it with zeros before inflating into it, whatever the compressed length:
// fuzz_import found spider.fbx with a few bytes changed (123 KB) that made `pattern info` grow to
// 24 GB and be killed by the kernel. Its tokenizer also reads nested records by recursion.
//
// The check walks the records as assimp's tokenizer does, and refuses (Error bad_mesh, naming
// the record, its byte offset and the sizes) a compressed array declaring more bytes than
// deflate can give from its compressed length (at most 1032 to 1), and records nested over
// 1000 deep (a real file nests under 20). What the tokenizer refuses anyway (a record or a
// value past its end, an unknown type, a bad sentinel) it leaves to assimp, which refuses the
// file before it reads any array. An ASCII FBX is left to assimp.
#pragma once

#include <string>
#include <string_view>

namespace pattern::detail {

void check_fbx_before_assimp(std::string_view bytes, const std::string& what);

}  // namespace pattern::detail

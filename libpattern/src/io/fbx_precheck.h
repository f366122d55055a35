// A check made before assimp 5.2.4 reads a binary FBX file. Its parser sizes the buffer of a
// zlib-compressed array from the count the array declares (4 or 8 bytes a value, in 32 bits: up
// to 4 GB) and zeroes it before inflating into it, whatever the compressed length: fuzz_import found
// spider.fbx with a few bytes changed (123 KB) that made `pattern info` grow to 24 GB and be
// killed by the kernel. Its tokenizer also reads nested records by recursion.
//
// The check walks the records as assimp's tokenizer does (over the file and the NUL assimp
// appends to it) and refuses (Error bad_mesh, naming the array, its record, their byte offsets
// and the sizes): a compressed array declaring more bytes than deflate can give from its
// compressed length (1032 to 1); compressed arrays declaring more than 64 MiB plus 64 times the
// file's size in all (a real file's arrays compress 2 to 10 times; a zip bomb within deflate's
// ratio is the case this stops); and records nested over 1000 deep (a real file nests under 20).
// Where the walk meets what the tokenizer refuses (a record or a value past its end, an unknown
// type) it stops and leaves the file to assimp, which refuses it before it reads any array; it
// does not test all the tokenizer tests (sentinel bytes, names without NUL, an unknown
// encoding), so such a file may be refused with this check's message instead. An ASCII FBX is
// left to assimp.
#pragma once

#include <string>
#include <string_view>

namespace pattern::detail {

void check_fbx_before_assimp(std::string_view bytes, const std::string& what);

}  // namespace pattern::detail

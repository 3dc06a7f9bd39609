#pragma once
// What a mesh file's first bytes say it is, whatever its name: files are
// renamed, mislabelled by exporters and compressed, and a reader chosen by
// the extension alone then reports nonsense (a triangle count read from text).
#include <filesystem>
#include <string>

namespace curvy::io_detail {

enum class Looks { Unknown, BinaryStl, AsciiStl, Obj, Ply, Zip, Gzip };

/// The format the file's content shows. Binary STL is judged by its size first
/// (84 + 50 * count == file size), which no text or archive meets by chance, since
/// any 80 bytes (even "solid", "ply" or "PK") may start its header. Unknown when
/// the file cannot be opened or shows no format plainly (the reader then reports).
Looks sniff_mesh_file(const std::filesystem::path& path);

/// "a 3MF (zip) file", "an OBJ file", ... for messages.
std::string describe(Looks looks);

}  // namespace curvy::io_detail

// Format dispatch and the mesh writers.
#include "curvy/io/mesh_io.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstring>
#include <ostream>

#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "curvy/io/detail/sniff.hpp"

namespace curvy {

namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

template <class T>
void put_le(std::ostream& out, T value) {
  static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big);
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
  out.write(bytes, sizeof(T));
}

void check_writable(const TriangleMesh& mesh, const std::filesystem::path& path) {
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    for (uint32_t v : mesh.faces[f])
      if (v >= mesh.vertices.size()) {
        throw Error(ErrorKind::Internal, "cannot write '" + path.string() + "': face " + std::to_string(f) +
                                             " refers to vertex " + std::to_string(v) + " but the mesh has " +
                                             std::to_string(mesh.vertices.size()) + " vertices");
      }
}

}  // namespace

namespace {

enum class Reader { None, Stl, Obj, Ply, ThreeMf };

Reader reader_for_extension(const std::string& ext) {
  if (ext == ".stl") return Reader::Stl;
  if (ext == ".obj") return Reader::Obj;
  if (ext == ".ply") return Reader::Ply;
  if (ext == ".3mf") return Reader::ThreeMf;
  return Reader::None;
}

Reader reader_for_content(io_detail::Looks looks) {
  using io_detail::Looks;
  switch (looks) {
    case Looks::BinaryStl: case Looks::AsciiStl: return Reader::Stl;
    case Looks::Obj: return Reader::Obj;
    case Looks::Ply: return Reader::Ply;
    case Looks::Zip: return Reader::ThreeMf;
    case Looks::Gzip: case Looks::Unknown: break;
  }
  return Reader::None;
}

TriangleMesh read_with(Reader r, const std::filesystem::path& path, const MeshReadOptions& opt) {
  switch (r) {
    case Reader::Stl: return read_stl(path, opt);
    case Reader::Obj: return read_obj(path, opt);
    case Reader::Ply: return read_ply(path, opt);
    case Reader::ThreeMf: return read_3mf(path, opt);
    case Reader::None: break;
  }
  throw Error(ErrorKind::Internal, "no reader for '" + path.string() + "'");
}

std::string named(const std::string& ext) { return ext.empty() ? "named without an extension" : "named " + ext; }

}  // namespace

TriangleMesh load_mesh(const std::filesystem::path& path, const MeshReadOptions& opt) {
  const std::string ext = lower_extension(path);
  std::error_code dir_ec;
  if (std::filesystem::is_directory(path, dir_ec))  // every format, 3MF (lib3mf) included
    throw Error(ErrorKind::Io, "cannot open mesh file '" + path.string() + "': it is a directory, not a file");
  const Reader by_name = reader_for_extension(ext);
  const io_detail::Looks looks = io_detail::sniff_mesh_file(path);
  const std::string file = "mesh file '" + path.string() + "'";
  if (looks == io_detail::Looks::Gzip)
    throw Error(ErrorKind::BadInput, file + ": this looks like a gzip-compressed file " + named(ext) +
                                         "; curvy reads uncompressed files: decompress it first (e.g. 'gzip -dc " +
                                         path.string() + " > model.stl') and give the result");
  const Reader by_content = reader_for_content(looks);
  if (by_content == Reader::None || by_content == by_name) {
    if (by_name != Reader::None) return read_with(by_name, path, opt);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
      throw Error(ErrorKind::Io, "cannot open " + file + ": it does not exist; check the path");
    throw Error(ErrorKind::BadInput, file + ": unknown extension '" + ext +
                                         "' and content of no known format; supported formats are .stl, .obj, "
                                         ".ply and .3mf");
  }
  // The content plainly shows another format than the name: read it as what it is.
  const std::string seen = "this looks like " + io_detail::describe(looks) + " " + named(ext);
  if (opt.notes) opt.notes->push_back(file + ": " + seen + "; read it as such");
  try {
    return read_with(by_content, path, opt);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::BadInput) throw;
    throw Error(ErrorKind::BadInput, std::string(e.what()) + " (" + seen + ", so it was read as one)");
  }
}

void write_ply(const TriangleMesh& mesh, const std::filesystem::path& path) {
  check_writable(mesh, path);
  const bool has_quality = !mesh.quality.empty() && mesh.quality.size() == mesh.vertices.size();
  write_file_atomically(
      path,
      [&](std::ostream& out) {
        out << "ply\nformat binary_little_endian 1.0\ncomment written by curvy\n"
            << "element vertex " << mesh.vertices.size() << "\n"
            << "property float x\nproperty float y\nproperty float z\n";
        if (has_quality) out << "property float quality\n";
        out << "element face " << mesh.faces.size() << "\n"
            << "property list uchar int vertex_indices\nend_header\n";
        for (size_t i = 0; i < mesh.vertices.size(); ++i) {
          const Vec3d& v = mesh.vertices[i];
          put_le(out, float(v.x));
          put_le(out, float(v.y));
          put_le(out, float(v.z));
          if (has_quality) put_le(out, mesh.quality[i]);
        }
        for (const Face& f : mesh.faces) {
          put_le(out, uint8_t(3));
          for (uint32_t v : f) put_le(out, int32_t(v));
        }
      },
      true);
}

void write_stl(const TriangleMesh& mesh, const std::filesystem::path& path) {
  check_writable(mesh, path);
  if (mesh.faces.size() > UINT32_MAX) {
    throw Error(ErrorKind::BadInput, "cannot write '" + path.string() + "': too many triangles for binary STL");
  }
  write_file_atomically(
      path,
      [&](std::ostream& out) {
        // The header must not start with "solid", or readers may take it for ASCII.
        char header[80] = {};
        std::snprintf(header, sizeof header, "binary STL written by curvy");
        out.write(header, sizeof header);
        put_le(out, uint32_t(mesh.faces.size()));
        for (size_t f = 0; f < mesh.faces.size(); ++f) {
          const Vec3d n = normalized(mesh.face_normal(f));
          put_le(out, float(n.x));
          put_le(out, float(n.y));
          put_le(out, float(n.z));
          for (uint32_t vi : mesh.faces[f]) {
            const Vec3d& v = mesh.vertices[vi];
            put_le(out, float(v.x));
            put_le(out, float(v.y));
            put_le(out, float(v.z));
          }
          put_le(out, uint16_t(0));
        }
      },
      true);
}

}  // namespace curvy

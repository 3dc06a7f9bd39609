// Format dispatch and the mesh writers.
#include "curvy/io/mesh_io.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstring>
#include <ostream>

#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"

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

TriangleMesh load_mesh(const std::filesystem::path& path, const MeshReadOptions& opt) {
  const std::string ext = lower_extension(path);
  std::error_code dir_ec;
  if (std::filesystem::is_directory(path, dir_ec))  // every format, 3MF (lib3mf) included
    throw Error(ErrorKind::Io, "cannot open mesh file '" + path.string() + "': it is a directory, not a file");
  if (ext == ".stl") return read_stl(path, opt);
  if (ext == ".obj") return read_obj(path, opt);
  if (ext == ".ply") return read_ply(path, opt);
  if (ext == ".3mf") return read_3mf(path, opt);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw Error(ErrorKind::Io, "cannot open mesh file '" + path.string() + "': it does not exist; check the path");
  }
  throw Error(ErrorKind::BadInput, "mesh file '" + path.string() + "': unknown extension '" + ext +
                                       "'; supported formats are .stl, .obj, .ply and .3mf");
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

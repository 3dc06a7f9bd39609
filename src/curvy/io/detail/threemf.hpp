#pragma once
// The 3MF reader's two entry points below read_3mf (mesh_io.hpp): a whole
// package held in memory, and one model part (the XML alone, no zip), so the
// fuzz targets and tests can reach each layer without a scratch file.
#include <filesystem>
#include <string_view>

#include "curvy/io/mesh_io.hpp"

namespace curvy::io_detail {

/// Reads a 3MF package (zip bytes). `name` is used in messages only.
TriangleMesh read_3mf_package(std::string_view zip_bytes, const std::filesystem::path& name,
                              const MeshReadOptions& opt = {});

/// Reads one 3MF model part (the XML of 3D/3dmodel.model) as the root of a
/// package without other parts. `name` is used in messages only.
TriangleMesh read_3mf_model_xml(std::string_view xml, const std::filesystem::path& name,
                                const MeshReadOptions& opt = {});

}  // namespace curvy::io_detail

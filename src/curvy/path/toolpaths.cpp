#include "curvy/path/toolpaths.hpp"

namespace curvy {

std::string_view role_name(ExtrusionRole role) {
  switch (role) {
    case ExtrusionRole::ExternalPerimeter: return "External perimeter";
    case ExtrusionRole::Perimeter: return "Perimeter";
    case ExtrusionRole::InternalInfill: return "Internal infill";
    case ExtrusionRole::SolidInfill: return "Solid infill";
    case ExtrusionRole::TopSolidInfill: return "Top solid infill";
    case ExtrusionRole::BridgeInfill: return "Bridge infill";
    case ExtrusionRole::Skirt: return "Skirt/Brim";
    case ExtrusionRole::SupportMaterial: return "Support material";
    case ExtrusionRole::SupportMaterialInterface: return "Support material interface";
  }
  return "Unknown";
}

}  // namespace curvy

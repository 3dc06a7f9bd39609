#pragma once
// Curvy's version, from the project() line of the top CMakeLists.txt (CURVY_VERSION):
// the one place it is kept.
namespace curvy {
inline constexpr const char* kVersion = CURVY_VERSION;
}  // namespace curvy

#pragma once
// The shared material palette. Every region type draws its wall and floor materials from the
// same lists (issue: "no shortcut cues"), so a classifier cannot key on colour.

#include <array>
#include <cstdint>

namespace semex::world {

struct Rgb {
  std::uint8_t r, g, b;
};

inline constexpr int kWallMaterialCount = 8;
inline constexpr std::array<Rgb, kWallMaterialCount> kWallPalette = {{
    {214, 208, 196},  // off-white
    {196, 200, 204},  // light grey
    {222, 214, 186},  // cream
    {190, 198, 182},  // pale green
    {200, 190, 180},  // beige
    {182, 192, 206},  // pale blue
    {214, 200, 200},  // pale pink
    {176, 176, 170},  // mid grey
}};

inline constexpr int kFloorMaterialCount = 6;
inline constexpr std::array<Rgb, kFloorMaterialCount> kFloorPalette = {{
    {120, 112, 100},  // grey-brown linoleum
    {140, 130, 110},  // sand
    {96, 104, 112},   // blue-grey carpet
    {150, 146, 140},  // light grey tiles
    {128, 100, 82},   // wood
    {110, 118, 100},  // olive
}};

inline constexpr Rgb kCeilingColour = {232, 232, 228};
inline constexpr Rgb kDoorFrameColour = {92, 80, 70};

}  // namespace semex::world

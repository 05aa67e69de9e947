#include "semex/io/world_draw.hpp"

#include <gtest/gtest.h>

#include "semex/world/load.hpp"

namespace semex::io {
namespace {

TEST(WorldDraw, RegionsAreColouredByLabelAndDoorsDrawn) {
  const world::World w = world::LoadWorld("paper-floor");
  const robot::Image im = DrawWorld(w);
  ASSERT_FALSE(im.empty());
  // Count pixels of the lab colour and of the door red.
  std::uint8_t lab[3];
  LabelColour("lab", lab);
  int lab_px = 0, red_px = 0;
  for (size_t i = 0; i + 2 < im.rgb.size(); i += 3) {
    lab_px += im.rgb[i] == lab[0] && im.rgb[i + 1] == lab[1] && im.rgb[i + 2] == lab[2];
    red_px += im.rgb[i] > 200 && im.rgb[i + 1] < 40 && im.rgb[i + 2] < 40;
  }
  EXPECT_GT(lab_px, im.width * im.height / 10);
  EXPECT_GT(red_px, 30);
}

}  // namespace
}  // namespace semex::io

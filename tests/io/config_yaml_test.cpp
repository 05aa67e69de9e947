#include "semex/io/config_yaml.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "semex/sim/sim_robot.hpp"
#include "support/eigen_testing.hpp"

namespace semex::io {
namespace {

TEST(ConfigYaml, PrintedDefaultsLoadBackUnchanged) {
  sim::SimConfig c;
  c.laser.beams = 181;
  c.odometry.alpha3 = 0.123;
  semex::testing::TempDir dir;
  std::ofstream(dir / "c.yaml") << ConfigToYaml(c);
  sim::SimConfig back;
  LoadConfigFile(dir / "c.yaml", &back);
  EXPECT_EQ(back.laser.beams, 181);
  EXPECT_DOUBLE_EQ(back.odometry.alpha3, 0.123);
  EXPECT_DOUBLE_EQ(back.camera.hfov_rad, c.camera.hfov_rad);
}

TEST(ConfigYaml, UnknownKeyAndBadValueAreErrors) {
  semex::testing::TempDir dir;
  std::ofstream(dir / "a.yaml") << "laser:\n  beams: 90\n  colour: red\n";
  sim::SimConfig c;
  try {
    LoadConfigFile(dir / "a.yaml", &c);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("laser.colour"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "b.yaml") << "laser:\n  beams: many\n";
  EXPECT_THROW(LoadConfigFile(dir / "b.yaml", &c), Error);
  std::ofstream(dir / "c.yaml") << "dt_s: 0.05\n";
  LoadConfigFile(dir / "c.yaml", &c);
  EXPECT_DOUBLE_EQ(c.dt_s, 0.05);
}

}  // namespace
}  // namespace semex::io

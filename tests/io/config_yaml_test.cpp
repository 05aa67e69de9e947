#include "semex/io/config_yaml.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "semex/perception/place_classifier.hpp"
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

TEST(ConfigYaml, ListsOfNumbers) {
  semex::testing::TempDir dir;
  std::ofstream(dir / "c.yaml") << "c_grid: [0.5, 5]\n";
  perception::ClassifierConfig c;
  LoadConfigFile(dir / "c.yaml", &c);
  EXPECT_EQ(c.c_grid, std::vector<double>({0.5, 5.0}));
  EXPECT_NE(ConfigToYaml(c).find("c_grid: [0.5, 5]"), std::string::npos);
  std::ofstream(dir / "d.yaml") << "c_grid: []\n";
  EXPECT_THROW(LoadConfigFile(dir / "d.yaml", &c), Error);
  std::ofstream(dir / "e.yaml") << "gamma_grid: [1, x]\n";
  EXPECT_THROW(LoadConfigFile(dir / "e.yaml", &c), Error);
}

TEST(ConfigYaml, MapsOfNamesToNumbers) {
  semex::testing::TempDir dir;
  std::ofstream(dir / "c.yaml") << "class_weights: {TR: 2, LAB: 0.5}\n";
  perception::ClassifierConfig c;
  LoadConfigFile(dir / "c.yaml", &c);
  EXPECT_EQ(c.class_weights, (std::map<std::string, double>{{"LAB", 0.5}, {"TR", 2.0}}));
  EXPECT_NE(ConfigToYaml(c).find("class_weights: {LAB: 0.5, TR: 2}"), std::string::npos) << ConfigToYaml(c);
  std::ofstream(dir / "d.yaml") << "class_weights: [1, 2]\n";
  EXPECT_THROW(LoadConfigFile(dir / "d.yaml", &c), Error);
  std::ofstream(dir / "e.yaml") << "class_weights: {TR: heavy}\n";
  try {
    LoadConfigFile(dir / "e.yaml", &c);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("class_weights.TR"), std::string::npos) << e.what();
  }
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

// Faults injected into the simulated robot (sim::FaultConfig): an exploration on two-rooms
// with each one ends by itself with a valid map, and the robot's fault log says what happened.
#include <gtest/gtest.h>

#include <string>

#include "semex/eval/place_eval.hpp"
#include "semex/explore/explorer.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/sim/visiting_route.hpp"
#include "semex/world/load.hpp"

namespace semex::sim {
namespace {

const perception::PlaceClassifier& Model() {
  static const perception::PlaceClassifier model = eval::LoadOrTrainDefaultModel(eval::DefaultCacheDir());
  return model;
}

struct FaultRun {
  explore::ExploreResult result;
  std::vector<std::pair<double, std::string>> faults;
  double sim_time_s = 0.0;
};

FaultRun ExploreWith(const FaultConfig& faults, const std::string& world_name = "two-rooms") {
  const world::World w = world::LoadWorld(world_name);
  SimConfig config;
  config.faults = faults;
  SimRobot robot(w, DefaultStartPose(w), config);
  FaultRun run;
  run.result = explore::Explore(robot, Model(), explore::ExplorerConfig{}, perception::GapConfig{}, false);
  run.faults = robot.FaultLog();
  run.sim_time_s = robot.Now();
  return run;
}

// The run ended by itself (within its time budget) with a map that passes Validate(), and
// the fault log holds an entry beginning with `what`.
void ExpectCleanEnd(const FaultRun& run, const std::string& what) {
  EXPECT_TRUE(run.result.map.Validate().empty()) << run.result.map.Validate().front();
  EXPECT_FALSE(run.result.map.nodes.empty());
  EXPECT_LE(run.sim_time_s, explore::ExplorerConfig{}.max_sim_time_s + 300.0);
  bool seen = false;
  for (const auto& [t, text] : run.faults) seen = seen || text.rfind(what, 0) == 0;
  EXPECT_TRUE(seen) << "no '" << what << "' in the fault log (" << run.faults.size() << " entries)";
}

TEST(SimFaults, LaserDropoutBurstsAndNanBeams) {
  FaultConfig f;
  f.laser_dropout_period_s = 15.0;
  f.laser_dropout_duration_s = 3.0;
  f.laser_nan_fraction = 0.2;
  const FaultRun run = ExploreWith(f);
  ExpectCleanEnd(run, "laser dropout began");
  ExpectCleanEnd(run, "NaN beams");
}

TEST(SimFaults, WheelSlip) {
  FaultConfig f;
  f.wheel_slip_period_s = 10.0;
  f.wheel_slip_duration_s = 2.0;
  ExpectCleanEnd(ExploreWith(f), "wheels slipping");
}

TEST(SimFaults, ADoorClosesAfterItWasSeen) {
  FaultConfig f;
  f.door_close = "TR1";
  f.door_close_at_s = 40.0;
  ExpectCleanEnd(ExploreWith(f), "door TR1 closed");
}

TEST(SimFaults, TheRobotIsKidnapped) {
  FaultConfig f;
  f.kidnap_at_s = 30.0;
  f.kidnap_dx_m = 1.5;
  f.kidnap_dyaw_rad = 0.8;
  ExpectCleanEnd(ExploreWith(f), "kidnapped");
}

TEST(SimFaults, ADarkCamera) {
  FaultConfig f;
  f.dark_from_s = 5.0;
  f.dark_until_s = 60.0;
  ExpectCleanEnd(ExploreWith(f), "camera dark");
}

// A fault names a door that is not there: refused when the robot is made.
TEST(SimFaults, AnUnknownDoorIsRefused) {
  const world::World w = world::LoadWorld("two-rooms");
  SimConfig config;
  config.faults.door_close = "nope";
  try {
    SimRobot robot(w, DefaultStartPose(w), config);
    FAIL() << "an unknown door was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sim.faults.door_close"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("TR1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semex::sim

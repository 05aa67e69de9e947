// semex: semantic visual exploration that builds image-based hybrid maps.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "apps/semex/commands.hpp"
#include "semex/base/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"semex: semantic visual exploration that builds image-based hybrid maps"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "semex 0.1.0");
  semex::app::AddWorldCommands(app);
  semex::app::AddSimCommands(app);
  semex::app::AddGapsCommand(app);
  semex::app::AddClassifierCommands(app);
  semex::app::AddRelaxCommand(app);
  semex::app::AddExploreCommand(app);
  semex::app::AddLocalizeCommands(app);
  semex::app::AddSimilarityCommand(app);
  semex::app::AddLoopsCommand(app);
  semex::app::AddBenchCommand(app);
  semex::app::AddConfigCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const semex::Error& e) {
    std::fprintf(stderr, "semex: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "semex: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

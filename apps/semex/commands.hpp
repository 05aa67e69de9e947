#pragma once
// Each group of subcommands registers itself on the CLI11 app.

#include <CLI/CLI.hpp>

namespace semex::app {

void AddWorldCommands(CLI::App& app);
void AddSimCommands(CLI::App& app);
void AddConfigCommand(CLI::App& app);
void AddGapsCommand(CLI::App& app);
void AddClassifierCommands(CLI::App& app);
void AddRelaxCommand(CLI::App& app);
void AddExploreCommand(CLI::App& app);
void AddLocalizeCommands(CLI::App& app);
void AddSimilarityCommand(CLI::App& app);
void AddLoopsCommand(CLI::App& app);
void AddBenchCommand(CLI::App& app);
void AddLabelCommands(CLI::App& app);
void AddViewCommand(CLI::App& app);
void AddSegmentationCommands(CLI::App& app);

}  // namespace semex::app

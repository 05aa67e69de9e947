// semex fit-labels: the construct label model (perception/construct_label.hpp) fitted on
// explorations of generated worlds (docs/classifier.md, "Construct labels").

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/semex/cli_util.hpp"
#include "apps/semex/commands.hpp"
#include "semex/base/error.hpp"
#include "semex/base/text_file.hpp"
#include "semex/eval/construct_eval.hpp"
#include "semex/io/config_yaml.hpp"
#include "semex/io/map_io.hpp"

namespace semex::app {
namespace {

// The true label of every construct of a run, by name, from its summary.json.
std::map<std::string, std::string> TrueLabels(const std::string& path) {
  nlohmann::json s;
  try {
    s = nlohmann::json::parse(ReadTextFile(path, 64u << 20, "64 MB"));
  } catch (const nlohmann::json::exception& e) {
    throw Error(path, "", std::string("not valid JSON: ") + e.what());
  }
  if (!s.is_object() || !s.contains("constructs") || !s["constructs"].is_array()) throw Error(path, "constructs", "missing or not a list");
  std::map<std::string, std::string> out;
  for (const nlohmann::json& c : s["constructs"]) {
    if (!c.is_object() || !c.contains("name") || !c.contains("true_label") || !c["name"].is_string() || !c["true_label"].is_string()) {
      throw Error(path, "constructs", "a construct without a name or true_label");
    }
    out[c["name"].get<std::string>()] = c["true_label"].get<std::string>();
  }
  return out;
}

}  // namespace

void AddLabelCommands(CLI::App& app) {
  struct Args {
    std::vector<std::string> runs;
    std::string config, out;
    double l2 = 1.0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("fit-labels", "Fit the construct label model on explorations (folders of semex explore: map.json + summary.json)");
  cmd->add_option("runs", a->runs, "run folders")->required();
  cmd->add_option("--config", a->config, "YAML config: explore.labels gives the cues switched on");
  cmd->add_option("--l2", a->l2, "L2 penalty on the standardised weights")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", a->out, "write the fitted explore.labels section here (YAML)");
  cmd->callback([a]() {
    const AppConfig config = LoadAppConfig(a->config);
    const perception::ConstructLabelConfig& start = config.explore.labels;
    std::vector<perception::LabelSample> samples;
    int constructs = 0, corridors = 0;
    for (const std::string& run : a->runs) {
      const map::HybridMap m = io::LoadMap(run + "/map.json");
      const std::map<std::string, std::string> truth = TrueLabels(run + "/summary.json");
      const std::vector<perception::LabelSample> s = eval::LabelSamples(m, truth, start);
      for (const map::Construct& c : m.constructs) {
        const auto it = truth.find(c.name);
        if (it == truth.end() || it->second.empty() || c.label_history.empty()) continue;
        ++constructs;
      }
      for (const perception::LabelSample& x : s) corridors += x.corridor && x.last ? 1 : 0;
      samples.insert(samples.end(), s.begin(), s.end());
    }
    if (samples.empty()) throw Error(a->runs.front(), "", "no construct with a label history and a true label in these runs");
    perception::LabelFitReport rep;
    const perception::ConstructLabelConfig fit = perception::FitConstructLabelModel(samples, start, a->l2, &rep);
    // The final label of every construct under the fitted model (its last revision).
    int final_right = 0, finals = 0;
    for (size_t k = 0; k < samples.size(); ++k) {
      if (!samples[k].last) continue;
      ++finals;
      final_right += (perception::CorridorProbability(samples[k].features, fit) > 0.5) == samples[k].corridor;
    }
    std::printf("%zu runs, %d constructs (%d corridors), %d revisions: %s after %d iterations, log loss %.4f, revisions right %.1f %%, final labels right %d/%d\n",
                a->runs.size(), constructs, corridors, rep.samples, rep.converged ? "converged" : "NOT converged", rep.iterations, rep.log_loss,
                100.0 * rep.accuracy, final_right, finals);
    std::ostringstream yaml;
    yaml << "explore:\n  labels:\n";
    std::istringstream lines(io::ConfigToYaml(fit));
    for (std::string line; std::getline(lines, line);) yaml << "    " << line << "\n";
    std::printf("%s", yaml.str().c_str());
    if (!a->out.empty()) {
      std::ofstream f(a->out);
      f << yaml.str();
      if (!f) throw Error(a->out, "--out", "cannot write");
    }
  });
}

}  // namespace semex::app

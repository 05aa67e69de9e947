#include "apps/semex/cli_util.hpp"

#include <sstream>
#include <vector>

#include "semex/base/error.hpp"
#include "semex/io/config_yaml.hpp"
#include "semex/io/files.hpp"

namespace semex::app {

Pose2 ParsePose(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(tok, &used));
      if (used != tok.size()) throw std::invalid_argument(tok);
    } catch (const std::exception&) {
      throw Error("", what, "'" + text + "' is not x,y[,yaw] (numbers separated by commas)");
    }
  }
  if (v.size() != 2 && v.size() != 3) throw Error("", what, "'" + text + "' is not x,y[,yaw]");
  return Pose2(v[0], v[1], v.size() == 3 ? v[2] : 0.0);
}

AppConfig LoadAppConfig(const std::string& path) {
  AppConfig config;
  if (!path.empty()) io::LoadConfigFile(path, &config);
  return config;
}

void WriteJson(const std::string& path, const std::string& json_text) { io::WriteFileAtomic(path, json_text + "\n"); }

}  // namespace semex::app

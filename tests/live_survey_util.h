// What the live survey tests share: processes spawned by pid, a client tailing the map server
// with each line stamped as it arrives, and the objects the live map held up to a time.
#pragma once

#include <signal.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/child_process.h"

namespace amaius {

using SteadyClock = std::chrono::steady_clock;

struct StampedLine {
  SteadyClock::time_point at;
  std::string text;
};

// `amaius client tail` on its own thread until the server closes the connection.
class StampedTail {
 public:
  explicit StampedTail(const std::string& command) : thread_([this, command] { Run(command); }) {}
  ~StampedTail() { Join(); }
  void Join() {
    if (thread_.joinable()) thread_.join();
  }
  std::vector<StampedLine> lines() {
    std::lock_guard lock(mutex_);
    return lines_;
  }

 private:
  void Run(const std::string& command) {
    FILE* client = popen((command + " 2>/dev/null").c_str(), "r");
    if (client == nullptr) return;
    char buffer[1 << 16];
    while (std::fgets(buffer, sizeof buffer, client) != nullptr) {
      std::lock_guard lock(mutex_);
      lines_.push_back({SteadyClock::now(), buffer});
    }
    pclose(client);
  }
  std::mutex mutex_;
  std::vector<StampedLine> lines_;
  std::thread thread_;
};

struct LiveObject {
  std::string class_name;
  Eigen::Vector3d centre_m;
};

// The live map's objects by id, as a client saw them up to a time.
inline std::map<int64_t, LiveObject> ObjectsSeenBy(const std::vector<StampedLine>& lines,
                                                   SteadyClock::time_point until) {
  std::map<int64_t, LiveObject> objects;
  const auto put = [&](const YAML::Node& o) {
    const YAML::Node c = o["centre_m"];
    objects[o["id"].as<int64_t>()] = {o["class"].as<std::string>(),
                                      {c[0].as<double>(), c[1].as<double>(), c[2].as<double>()}};
  };
  for (const StampedLine& line : lines) {
    if (line.at > until) break;
    const YAML::Node message = YAML::Load(line.text);
    const std::string type = message["type"].as<std::string>("");
    if (type == "snapshot") {
      objects.clear();
      for (const YAML::Node& o : message["objects"]) put(o);
    } else if (type == "object") {
      if (message["op"].as<std::string>() == "removed") {
        objects.erase(message["id"].as<int64_t>());
      } else {
        put(message["object"]);
      }
    }
  }
  return objects;
}

// The distance from each live object to the nearest object of its class in a report.json.
inline double NearestInReport(const YAML::Node& report, const LiveObject& object) {
  double nearest_m = 1e9;
  for (const YAML::Node& o : report["objects"]) {
    if (o["class"].as<std::string>() != object.class_name) continue;
    const YAML::Node c = o["centre_m"];
    const Eigen::Vector3d at(c[0].as<double>(), c[1].as<double>(), c[2].as<double>());
    nearest_m = std::min(nearest_m, (at - object.centre_m).norm());
  }
  return nearest_m;
}

// Whether a map.ply is the survey's, its points with the objects they lie in (not the SLAM's).
inline bool PlyHoldsObjects(const std::filesystem::path& ply) {
  std::ifstream in(ply);
  for (std::string line; std::getline(in, line) && line != "end_header";) {
    if (line == "property int object") return true;
  }
  return false;
}

}  // namespace amaius

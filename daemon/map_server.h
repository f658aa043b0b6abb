// The map-update server: TCP, JSON Lines, protocol amaius.live/1 (docs/protocol.md). A client
// gets a hello, then (after its token where one is set) a snapshot of the objects, passages,
// hazards, trajectory and status, then deltas as the map changes, poses at a set rate and a
// status line a second. It may ask for a snapshot again or for the report. Each client has a
// bounded send queue: one that stops reading is dropped with the reason logged, and never
// stalls the daemon; malformed requests get an error line, and past a limit a disconnect.
#pragma once

#include <Eigen/Geometry>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "core/logging.h"
#include "core/settings.h"
#include "daemon/map_deltas.h"
#include "drivers/asio.h"

namespace amaius {

struct ServerStats {
  size_t clients = 0;         // connected now
  uint64_t connections = 0;   // accepted since the start
  uint64_t refused = 0;       // over the connection limit or a wrong token
  uint64_t dropped_slow = 0;  // their send queue overflowed
  uint64_t bad_lines = 0;
  uint64_t lines_sent = 0;
};

class MapServer {
 public:
  // Throws std::runtime_error when the address cannot be listened on, or when it is not
  // loopback and no token is set.
  MapServer(boost::asio::io_context& io, const ServerSettings& settings);
  ~MapServer();
  void Start();
  void Stop();
  uint16_t port() const { return port_; }

  // From any thread.
  void PublishMap(std::shared_ptr<const SurveyMap> map);
  void PublishPose(double t_s, const Eigen::Isometry3d& world_from_cam);
  void PublishStatus(const std::string& status_json);
  // What an export request is answered with: the report as report.json has it.
  void SetReport(std::function<std::string()> report_json);
  ServerStats stats() const;

  static constexpr const char* kProtocol = "amaius.live/1";
  static constexpr size_t kMaxLineBytes = 4096;
  static constexpr size_t kMaxTrajectory = 100000;  // poses kept for snapshots

 private:
  struct Client;
  void Accept();
  void Welcome(const std::shared_ptr<Client>& client);
  void Read(const std::shared_ptr<Client>& client);
  void Handle(const std::shared_ptr<Client>& client, const std::string& line);
  void Send(const std::shared_ptr<Client>& client, std::string line);
  void Broadcast(const std::string& line);
  void WriteNext(const std::shared_ptr<Client>& client);
  void Drop(const std::shared_ptr<Client>& client, const std::string& reason);
  std::string Snapshot() const;

  boost::asio::io_context& io_;
  ServerSettings settings_;
  std::shared_ptr<spdlog::logger> log_;
  boost::asio::ip::tcp::acceptor acceptor_;
  uint16_t port_ = 0;
  bool running_ = false;
  std::set<std::shared_ptr<Client>> clients_;
  // The map as the io thread knows it.
  MapDeltas deltas_;
  std::vector<std::string> trajectory_;  // [t, x, y, z] each
  std::string status_ = "{}";
  double last_pose_t_s_ = -1e9;
  std::function<std::string()> report_;
  mutable std::mutex stats_mutex_;
  ServerStats stats_;
};

}  // namespace amaius

#include "daemon/map_server.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "core/flat_json.h"
#include "daemon/telemetry_sender.h"

namespace amaius {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

struct MapServer::Client {
  explicit Client(asio::io_context& io) : socket(io), input(kMaxLineBytes) {}
  tcp::socket socket;
  asio::streambuf input;
  std::deque<std::string> queue;  // lines waiting to be sent
  size_t queued_bytes = 0;        // queued and being written
  bool writing = false, authenticated = false, closed = false;
  int bad_lines = 0;
  std::string peer;
};

MapServer::MapServer(asio::io_context& io, const ServerSettings& settings)
    : io_(io), settings_(settings), log_(ModuleLogger("server")), acceptor_(io) {
  const asio::ip::address address = asio::ip::make_address(settings.listen);
  if (!address.is_loopback() && settings.token.empty()) {
    throw std::runtime_error(
        fmt::format("server.listen is {}, not loopback: set server.token", settings.listen));
  }
  const tcp::endpoint endpoint(address, static_cast<uint16_t>(settings.port));
  try {
    acceptor_.open(endpoint.protocol());
    acceptor_.set_option(tcp::acceptor::reuse_address(true));
    acceptor_.bind(endpoint);
    acceptor_.listen();
  } catch (const boost::system::system_error& e) {
    throw std::runtime_error(
        fmt::format("cannot listen on {}:{}: {}", settings.listen, settings.port, e.what()));
  }
  port_ = acceptor_.local_endpoint().port();
}

MapServer::~MapServer() {
  boost::system::error_code ignored;
  acceptor_.close(ignored);
  for (const auto& client : clients_) client->socket.close(ignored);
}

void MapServer::Start() {
  asio::post(io_, [this] {
    running_ = true;
    log_->info("map updates on {}:{} ({})", settings_.listen, port_, kProtocol);
    Accept();
  });
}

void MapServer::Stop() {
  asio::post(io_, [this] {
    running_ = false;
    boost::system::error_code ignored;
    acceptor_.close(ignored);
    for (const auto& client : clients_) {
      client->closed = true;
      client->socket.close(ignored);
    }
    clients_.clear();
    std::lock_guard lock(stats_mutex_);
    stats_.clients = 0;
  });
}

ServerStats MapServer::stats() const {
  std::lock_guard lock(stats_mutex_);
  return stats_;
}

void MapServer::SetReport(std::function<std::string()> report_json) {
  asio::post(io_, [this, report_json = std::move(report_json)]() mutable {
    report_ = std::move(report_json);
  });
}

void MapServer::Accept() {
  auto client = std::make_shared<Client>(io_);
  acceptor_.async_accept(client->socket, [this, client](const boost::system::error_code& error) {
    if (error || !running_) return;
    boost::system::error_code ignored;
    const tcp::endpoint peer = client->socket.remote_endpoint(ignored);
    client->peer = fmt::format("{}:{}", peer.address().to_string(), peer.port());
    if (clients_.size() >= static_cast<size_t>(settings_.max_clients)) {
      // Told why, then closed: a refused client costs one short write.
      const auto line =
          std::make_shared<std::string>(R"({"type": "error", "reason": "too many clients"})"
                                        "\n");
      asio::async_write(client->socket, asio::buffer(*line),
                        [client, line](const boost::system::error_code&, size_t) {
                          boost::system::error_code closing;
                          client->socket.close(closing);
                        });
      std::lock_guard lock(stats_mutex_);
      ++stats_.refused;
    } else {
      clients_.insert(client);
      {
        std::lock_guard lock(stats_mutex_);
        ++stats_.connections;
        stats_.clients = clients_.size();
      }
      Send(client, fmt::format(R"({{"type": "hello", "protocol": "{}", "auth": {}}})", kProtocol,
                               settings_.token.empty() ? "false" : "true"));
      if (settings_.token.empty()) Welcome(client);
      Read(client);
    }
    Accept();
  });
}

void MapServer::Welcome(const std::shared_ptr<Client>& client) {
  client->authenticated = true;
  Send(client, Snapshot());
}

std::string MapServer::Snapshot() const {
  return fmt::format(
      R"({{"type": "snapshot", "objects": [{}], "passages": [{}], "hazards": [{}], "trajectory": [{}], "status": {}}})",
      deltas_.ObjectsJson(), deltas_.PassagesJson(), deltas_.HazardsJson(),
      fmt::join(trajectory_, ", "), status_);
}

void MapServer::Read(const std::shared_ptr<Client>& client) {
  asio::async_read_until(
      client->socket, client->input, '\n',
      [this, client](const boost::system::error_code& error, size_t size) {
        if (client->closed) return;
        if (error == asio::error::not_found)
          return Drop(client, fmt::format("a request longer than {} bytes", kMaxLineBytes));
        if (error)
          return Drop(client, error == asio::error::eof ? "disconnected" : error.message());
        std::string line(asio::buffers_begin(client->input.data()),
                         asio::buffers_begin(client->input.data()) + static_cast<long>(size));
        client->input.consume(size);
        while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
        if (!line.empty()) Handle(client, line);
        if (!client->closed) Read(client);
      });
}

void MapServer::Handle(const std::shared_ptr<Client>& client, const std::string& line) {
  const FlatJson request = ParseFlatJson(line, kMaxLineBytes);
  const auto type = request.members.find("type");
  const auto bad = [&](const std::string& reason) {
    {
      std::lock_guard lock(stats_mutex_);
      ++stats_.bad_lines;
    }
    if (++client->bad_lines >= settings_.max_bad_lines)
      return Drop(client, "too many bad requests");
    Send(client, fmt::format(R"({{"type": "error", "reason": {}}})", JsonString(reason)));
  };
  if (!request.error.empty()) return bad("not a JSON object: " + request.error);
  if (type == request.members.end()) return bad("no \"type\"");
  if (!client->authenticated) {
    const auto token = request.members.find("token");
    if (type->second != "auth" || token == request.members.end() ||
        token->second != settings_.token) {
      {
        std::lock_guard lock(stats_mutex_);
        ++stats_.refused;
      }
      Send(client, R"({"type": "error", "reason": "authentication failed"})");
      return Drop(client, "authentication failed");
    }
    return Welcome(client);
  }
  if (type->second == "snapshot") {
    Send(client, Snapshot());
  } else if (type->second == "export") {
    std::string report = report_ ? report_() : std::string();
    std::replace(report.begin(), report.end(), '\n', ' ');  // JSON whitespace: one line
    Send(client, report.empty() ? std::string(R"({"type": "error", "reason": "no map yet"})")
                                : fmt::format(R"({{"type": "export", "report": {}}})", report));
  } else if (type->second == "ping") {
    Send(client, R"({"type": "pong"})");
  } else {
    bad("unknown request type " + JsonString(type->second));
  }
}

void MapServer::Send(const std::shared_ptr<Client>& client, std::string line) {
  if (client->closed) return;
  line.push_back('\n');
  client->queued_bytes += line.size();
  client->queue.push_back(std::move(line));
  if (client->queued_bytes > static_cast<size_t>(settings_.client_queue_kb) * 1024) {
    {
      std::lock_guard lock(stats_mutex_);
      ++stats_.dropped_slow;
    }
    return Drop(client, fmt::format("not reading: {} kB waiting", client->queued_bytes / 1024));
  }
  if (!client->writing) WriteNext(client);
}

void MapServer::WriteNext(const std::shared_ptr<Client>& client) {
  if (client->queue.empty() || client->closed) {
    client->writing = false;
    return;
  }
  // Everything queued in one write: a client that reads keeps up with bursts.
  client->writing = true;
  auto batch = std::make_shared<std::vector<std::string>>();
  while (!client->queue.empty()) {
    batch->push_back(std::move(client->queue.front()));
    client->queue.pop_front();
  }
  std::vector<asio::const_buffer> buffers;
  for (const std::string& line : *batch) buffers.push_back(asio::buffer(line));
  asio::async_write(client->socket, buffers,
                    [this, client, batch](const boost::system::error_code& error, size_t bytes) {
                      if (client->closed) return;
                      if (error) return Drop(client, error.message());
                      client->queued_bytes -= bytes;
                      {
                        std::lock_guard lock(stats_mutex_);
                        stats_.lines_sent += batch->size();
                      }
                      WriteNext(client);
                    });
}

void MapServer::Drop(const std::shared_ptr<Client>& client, const std::string& reason) {
  if (client->closed) return;
  client->closed = true;
  log_->info("client {} {}", client->peer,
             reason == "disconnected" ? "left" : "dropped: " + reason);
  boost::system::error_code ignored;
  client->socket.close(ignored);
  clients_.erase(client);
  std::lock_guard lock(stats_mutex_);
  stats_.clients = clients_.size();
}

void MapServer::Broadcast(const std::string& line) {
  // A copy of the set: a client may be dropped while its line is queued.
  const std::vector<std::shared_ptr<Client>> clients(clients_.begin(), clients_.end());
  for (const auto& client : clients) {
    if (client->authenticated) Send(client, line);
  }
}

void MapServer::PublishMap(std::shared_ptr<const SurveyMap> map) {
  asio::post(io_, [this, map = std::move(map)] {
    for (const std::string& line : deltas_.Update(*map)) Broadcast(line);
  });
}

void MapServer::PublishPose(double t_s, const Eigen::Isometry3d& world_from_cam) {
  asio::post(io_, [this, t_s, world_from_cam] {
    if (t_s - last_pose_t_s_ < 1.0 / settings_.pose_rate_hz) return;
    last_pose_t_s_ = t_s;
    const Eigen::Vector3d p = world_from_cam.translation();
    const double yaw_rad = HeadingRad(world_from_cam);
    if (trajectory_.size() < kMaxTrajectory)
      trajectory_.push_back(
          fmt::format("[{:.3f}, {:.3f}, {:.3f}, {:.3f}]", t_s, p.x(), p.y(), p.z()));
    Broadcast(fmt::format(
        R"({{"type": "pose", "t_s": {:.3f}, "position_m": [{:.3f}, {:.3f}, {:.3f}], "yaw_rad": {:.4f}}})",
        t_s, p.x(), p.y(), p.z(), yaw_rad));
  });
}

void MapServer::PublishStatus(const std::string& status_json) {
  asio::post(io_, [this, status_json] {
    status_ = status_json;
    Broadcast(fmt::format(R"({{"type": "status", "status": {}}})", status_json));
  });
}

}  // namespace amaius

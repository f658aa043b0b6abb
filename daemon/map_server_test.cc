// The map-update server over real loopback sockets: snapshot and deltas to many clients, a
// client that never reads, malformed requests, the connection limit, tokens and exports.
#include "daemon/map_server.h"

#include <gtest/gtest.h>

#include <thread>

namespace amaius {
namespace {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

// A blocking client reading whole lines.
class LineClient {
 public:
  explicit LineClient(uint16_t port) : socket_(io_) {
    socket_.connect({asio::ip::make_address("127.0.0.1"), port});
  }
  std::string Line() {
    boost::system::error_code error;
    const size_t size = asio::read_until(socket_, input_, '\n', error);
    if (error) return "EOF";
    std::string line(asio::buffers_begin(input_.data()),
                     asio::buffers_begin(input_.data()) + static_cast<long>(size) - 1);
    input_.consume(size);
    return line;
  }
  // The next line of this type, skipping others.
  std::string Next(const std::string& type) {
    for (std::string line = Line(); line != "EOF"; line = Line()) {
      if (line.find("\"type\": \"" + type + "\"") != std::string::npos) return line;
    }
    return "EOF";
  }
  void Send(const std::string& line) { asio::write(socket_, asio::buffer(line + "\n")); }

 private:
  asio::io_context io_;
  tcp::socket socket_;
  asio::streambuf input_;
};

std::shared_ptr<SurveyMap> MapWithAChairAt(double x_m) {
  auto map = std::make_shared<SurveyMap>();
  ObjectVolume chair;
  chair.id = 7;
  chair.class_name = "chair";
  chair.box.centre_m = {x_m, 1.0, 0.45};
  chair.box.size_m = {0.5, 0.5, 0.9};
  map->amaius.objects.push_back(chair);
  PassageReport passage;
  passage.name = "door";
  passage.clear_width_m = 0.95;
  passage.verdicts.push_back({"ada", Verdict::kPass, 0});
  map->access.passages.push_back(passage);
  return map;
}

class MapServerTest : public ::testing::Test {
 protected:
  void Start(ServerSettings settings) {
    settings.port = 0;  // any free port
    server_ = std::make_unique<MapServer>(io_, settings);
    server_->Start();
    thread_ = std::thread([this] { io_.run(); });
  }
  void TearDown() override {
    if (server_) server_->Stop();
    work_.reset();
    io_.stop();
    if (thread_.joinable()) thread_.join();
  }
  void WaitForClients(size_t n) {
    for (int i = 0; i < 500 && server_->stats().clients != n; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_EQ(server_->stats().clients, n);
  }

  asio::io_context io_;
  asio::executor_work_guard<asio::io_context::executor_type> work_ = asio::make_work_guard(io_);
  std::unique_ptr<MapServer> server_;
  std::thread thread_;
};

TEST_F(MapServerTest, FiftyClientsGetTheSnapshotThenTheSameDeltas) {
  Start({});
  server_->PublishMap(MapWithAChairAt(2.0));
  server_->PublishStatus(R"({"tracking": "tracking"})");
  std::vector<std::unique_ptr<LineClient>> clients;
  for (int i = 0; i < 50; ++i) clients.push_back(std::make_unique<LineClient>(server_->port()));
  WaitForClients(50);
  for (auto& client : clients) {
    EXPECT_NE(client->Line().find(R"("protocol": "amaius.live/1")"), std::string::npos);
    const std::string snapshot = client->Next("snapshot");
    EXPECT_NE(snapshot.find(R"("class": "chair")"), std::string::npos);
    EXPECT_NE(snapshot.find(R"("name": "door")"), std::string::npos);
    EXPECT_NE(snapshot.find(R"("tracking": "tracking")"), std::string::npos);
  }
  // The chair moves 20 cm in the next rebuild: the same object, updated; a second one appears.
  auto next = MapWithAChairAt(2.2);
  ObjectVolume table = next->amaius.objects[0];
  table.class_name = "dining table";
  table.box.centre_m.x() = 5;
  next->amaius.objects.push_back(table);
  next->access.passages[0].verdicts[0].verdict = Verdict::kPinch;
  server_->PublishMap(next);
  server_->PublishPose(1.0, Eigen::Isometry3d::Identity());
  for (auto& client : clients) {
    const std::string updated = client->Next("object");
    EXPECT_NE(updated.find(R"("op": "updated")"), std::string::npos) << updated;
    EXPECT_NE(updated.find(R"("id": 1,)"), std::string::npos) << updated;  // its id kept
    EXPECT_NE(client->Next("object").find(R"("op": "added")"), std::string::npos);
    EXPECT_NE(client->Next("passage").find(R"("was": "pass")"), std::string::npos);
    EXPECT_NE(client->Next("pose").find(R"("position_m": [0.000, 0.000, 0.000])"),
              std::string::npos);
  }
  // A later map without the table: removed.
  server_->PublishMap(MapWithAChairAt(2.2));
  EXPECT_NE(clients[0]->Next("object").find(R"("op": "removed", "id": 2)"), std::string::npos);
}

TEST_F(MapServerTest, AClientThatNeverReadsIsDroppedAndTheOthersGoOn) {
  Start({.client_queue_kb = 256});
  LineClient stalled(server_->port()), reader(server_->port());
  WaitForClients(2);
  std::atomic<bool> done{false};
  std::thread reading([&] {
    while (!done) {
      if (reader.Line() == "EOF") return;
    }
  });
  const std::string padding(1000, 'x');
  for (int i = 0; i < 20000 && server_->stats().dropped_slow == 0; ++i) {
    server_->PublishStatus(R"({"padding": ")" + padding + R"("})");
    if (i % 10 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));  // 10 MB/s
  }
  for (int i = 0; i < 500 && server_->stats().dropped_slow == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(server_->stats().dropped_slow, 1u);
  WaitForClients(1);  // the reader is still there
  done = true;
  server_->PublishStatus(R"({"last": true})");
  reading.join();
}

TEST_F(MapServerTest, MalformedRequestsGetErrorsThenADisconnect) {
  Start({.max_bad_lines = 3});
  LineClient client(server_->port());
  client.Next("snapshot");
  client.Send(R"({"type": "snapshot"})");
  EXPECT_NE(client.Next("snapshot"), "EOF");  // asked again
  client.Send("not json");
  EXPECT_NE(client.Next("error").find("not a JSON object"), std::string::npos);
  client.Send(R"({"type": "fly"})");
  EXPECT_NE(client.Next("error").find("unknown request type"), std::string::npos);
  client.Send(R"({"no": "type"})");
  EXPECT_EQ(client.Next("error"), "EOF");  // the third bad line: disconnected
  EXPECT_EQ(server_->stats().bad_lines, 3u);
  LineClient other(server_->port());  // the server is unaffected
  EXPECT_NE(other.Next("snapshot"), "EOF");
}

TEST_F(MapServerTest, RefusesClientsOverTheLimit) {
  Start({.max_clients = 2});
  LineClient a(server_->port()), b(server_->port());
  WaitForClients(2);
  LineClient c(server_->port());
  EXPECT_NE(c.Line().find("too many clients"), std::string::npos);
  EXPECT_EQ(c.Line(), "EOF");
  EXPECT_EQ(server_->stats().refused, 1u);
}

TEST_F(MapServerTest, ATokenIsNeededOffLoopbackAndChecked) {
  asio::io_context io;
  EXPECT_THROW(MapServer(io, {.listen = "0.0.0.0", .port = 0}), std::runtime_error);
  Start({.token = "s3cret"});
  LineClient wrong(server_->port());
  EXPECT_NE(wrong.Line().find(R"("auth": true)"), std::string::npos);
  wrong.Send(R"({"type": "snapshot"})");
  EXPECT_NE(wrong.Next("error").find("authentication failed"), std::string::npos);
  EXPECT_EQ(wrong.Line(), "EOF");
  LineClient right(server_->port());
  right.Send(R"({"type": "auth", "token": "s3cret"})");
  EXPECT_NE(right.Next("snapshot"), "EOF");
}

TEST_F(MapServerTest, AnswersAnExportWithTheReportOnOneLine) {
  Start({});
  LineClient client(server_->port());
  client.Next("snapshot");
  client.Send(R"({"type": "export"})");
  EXPECT_NE(client.Next("error").find("no map yet"), std::string::npos);
  server_->SetReport(
      [] { return std::string("{\"schema\": \"amaius.report/1\",\n \"objects\": []}\n"); });
  client.Send(R"({"type": "export"})");
  EXPECT_EQ(client.Next("export"),
            R"({"type": "export", "report": {"schema": "amaius.report/1",  "objects": []} })");
}

}  // namespace
}  // namespace amaius

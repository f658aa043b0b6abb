// amaius client: a client of the map-update server (docs/protocol.md).
#include <fmt/format.h>

#include <cstdio>
#include <fstream>

#include "core/flat_json.h"
#include "daemon/cli_common.h"
#include "daemon/commands.h"
#include "drivers/asio.h"

namespace amaius {
namespace {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

CommandLine ClientSpec() {
  CommandLine cli(
      "amaius client [--connect HOST:PORT] [--token T] tail|snapshot|status|save DIR\n"
      "       amaius client telemetry --listen PORT",
      "Talks to a running survey's map-update server: tail prints every line as it comes,\n"
      "snapshot the current map, status the next status line, save DIR writes the\n"
      "report (report.json) into DIR. telemetry prints the UDP telemetry datagrams that\n"
      "arrive on PORT (a survey sends them to server.telemetry_to).");
  cli.Positionals("ACTION [DIR]", "tail, snapshot, status, save DIR, or telemetry", 1, 2)
      .Option("listen", "PORT", "telemetry: the UDP port to listen on")
      .Option("connect", "HOST:PORT", "the server (default 127.0.0.1:server.port)")
      .Option("token", "T", "the server's token, where it wants one")
      .Option("lines", "N", "tail, telemetry: stop after N lines");
  AddCommonOptions(cli);
  return cli;
}

// The type of one protocol line ("" when it has none).
std::string TypeOf(const std::string& line) {
  const size_t at = line.find(R"("type": ")");
  if (at == std::string::npos) return "";
  const size_t start = at + 9, end = line.find('"', start);
  return end == std::string::npos ? "" : line.substr(start, end - start);
}

int Telemetry(const CommandLine& cli) {
  if (!cli.Has("listen")) throw UsageError("telemetry needs --listen PORT");
  const int port = cli.GetInt("listen", 0, 1, 65535);
  const int64_t max_lines = cli.GetInt("lines", 0, 0, 1 << 30);
  asio::io_context io;
  asio::ip::udp::socket socket(io);
  try {
    socket.open(asio::ip::udp::v4());
    socket.bind({asio::ip::address_v4::any(), static_cast<uint16_t>(port)});
  } catch (const boost::system::system_error& e) {
    throw InputError(fmt::format("cannot listen on UDP port {}: {}", port, e.what()));
  }
  std::array<char, 2048> datagram{};
  for (int64_t lines = 0; max_lines == 0 || lines < max_lines; ++lines) {
    const size_t size = socket.receive(asio::buffer(datagram));
    std::printf("%.*s\n", static_cast<int>(size), datagram.data());
    std::fflush(stdout);
  }
  return kExitOk;
}

int Client(const CommandLine& cli) {
  const CommonSetup setup = LoadCommon(cli);
  const std::string action = cli.positionals()[0];
  if (action == "telemetry") return Telemetry(cli);
  if (action != "tail" && action != "snapshot" && action != "status" && action != "save") {
    throw UsageError("expected tail, snapshot, status or save DIR, got '" + action + "'");
  }
  if (action == "save" && cli.positionals().size() != 2)
    throw UsageError("save needs a folder: save DIR");
  std::string host = "127.0.0.1", port = std::to_string(setup.settings.server.port);
  if (cli.Has("connect")) {
    const std::string target = cli.Get("connect");
    const size_t colon = target.rfind(':');
    if (colon == std::string::npos)
      throw UsageError("--connect: expected HOST:PORT, got '" + target + "'");
    host = target.substr(0, colon);
    port = target.substr(colon + 1);
  }
  const int64_t max_lines = cli.GetInt("lines", 0, 0, 1 << 30);

  asio::io_context io;
  tcp::socket socket(io);
  try {
    asio::connect(socket, tcp::resolver(io).resolve(host, port));
  } catch (const boost::system::system_error& e) {
    throw InputError(fmt::format("cannot reach the server at {}:{}: {}", host, port, e.what()));
  }
  const auto send = [&](const std::string& line) {
    asio::write(socket, asio::buffer(line + "\n"));
  };
  if (cli.Has("token"))
    send(fmt::format(R"({{"type": "auth", "token": {}}})", JsonString(cli.Get("token"))));
  if (action == "save") send(R"({"type": "export"})");

  asio::streambuf input;
  int64_t lines = 0;
  boost::system::error_code error;
  while (true) {
    const size_t size = asio::read_until(socket, input, '\n', error);
    if (error) break;
    std::string line(asio::buffers_begin(input.data()),
                     asio::buffers_begin(input.data()) + static_cast<long>(size));
    input.consume(size);
    line.pop_back();
    const std::string type = TypeOf(line);
    if (type == "error") {
      std::fprintf(stderr, "server: %s\n", line.c_str());
      if (action != "tail") return kExitFailure;
    }
    if (action == "tail") {
      std::puts(line.c_str());
      std::fflush(stdout);
      if (max_lines > 0 && ++lines >= max_lines) return kExitOk;
    } else if (type == action || (action == "save" && type == "export")) {
      if (action != "save") {
        std::puts(line.c_str());
        return kExitOk;
      }
      const size_t start = line.find(R"("report": )");
      const std::filesystem::path dir = cli.positionals()[1];
      std::filesystem::create_directories(dir);
      std::ofstream(dir / "report.json")
          << line.substr(start + 10, line.size() - start - 11) << "\n";
      std::printf("report -> %s\n", (dir / "report.json").string().c_str());
      return kExitOk;
    }
  }
  if (action == "tail" && error == asio::error::eof) return kExitOk;
  throw InputError("the server closed the connection: " + error.message());
}

}  // namespace

int ClientCommand(const std::vector<std::string>& args) {
  return RunGuarded("amaius client", ClientSpec(), Client, args);
}

}  // namespace amaius

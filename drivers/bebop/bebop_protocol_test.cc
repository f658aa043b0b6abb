// ARNetworkAL framing, the ARCommands table, discovery JSON and navdata frames, against the
// byte sequences of an independent client (npm node-bebop 0.6.0) and PROTOCOLS.md's tables.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "drivers/bebop/arcommands.h"
#include "drivers/bebop/arnetwork.h"
#include "drivers/bebop/bebop_navdata.h"
#include "drivers/bebop/discovery.h"

namespace amaius {
namespace {

using Bytes = std::vector<uint8_t>;

Bytes Frame(FrameType type, uint8_t buffer, uint8_t sequence, const Bytes& payload) {
  Bytes datagram;
  AppendFrame(datagram, type, buffer, sequence, payload);
  return datagram;
}

TEST(ArNetwork, FramesAsNodeBebopSendsThem) {
  // AllStates on buffer 10, the ack of event 1, a pong: node-bebop's bytes.
  EXPECT_EQ(Frame(FrameType::kData, 10, 1, EncodeCommand(BebopCommand::kAllStates)),
            (Bytes{0x02, 0x0a, 0x01, 0x0b, 0, 0, 0, 0x00, 0x04, 0x00, 0x00}));
  EXPECT_EQ(Frame(FrameType::kAck, 254, 1, {0x01}), (Bytes{0x01, 0xfe, 0x01, 0x08, 0, 0, 0, 0x01}));
  EXPECT_EQ(Frame(FrameType::kData, bebop_buffer::kPong, 1, {1, 0, 0, 0, 2, 0, 0, 0}),
            (Bytes{0x02, 0x01, 0x01, 0x0f, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0}));
}

TEST(ArNetwork, SplitsSeveralFramesOfOneDatagram) {
  Bytes datagram = Frame(FrameType::kData, 127, 7,
                         EncodeCommand(BebopCommand::kSpeedChanged, {0.5, -0.25, 0.0}));
  const Bytes second = Frame(FrameType::kDataWithAck, 126, 3,
                             EncodeCommand(BebopCommand::kBatteryStateChanged, {int64_t{64}}));
  datagram.insert(datagram.end(), second.begin(), second.end());
  const SplitResult split = SplitFrames(datagram);
  ASSERT_TRUE(split.error.empty()) << split.error;
  ASSERT_EQ(split.frames.size(), 2u);
  EXPECT_EQ(split.frames[0].buffer, 127);
  EXPECT_EQ(split.frames[0].sequence, 7);
  EXPECT_EQ(split.frames[0].payload.size(), 16u);
  EXPECT_EQ(split.frames[1].type, FrameType::kDataWithAck);
  EXPECT_EQ(split.frames[1].payload.size(), 5u);
}

TEST(ArNetwork, RejectsBadSizesAndTypesButKeepsTheFramesBefore) {
  Bytes datagram = Frame(FrameType::kData, 127, 1, {1, 2, 3});
  Bytes bad = datagram;
  bad[3] = 200;  // longer than the datagram
  EXPECT_FALSE(SplitFrames(bad).error.empty());
  EXPECT_TRUE(SplitFrames(bad).frames.empty());
  bad = datagram;
  bad[3] = 6;  // shorter than the header
  EXPECT_FALSE(SplitFrames(bad).error.empty());
  bad = datagram;
  bad[0] = 9;
  EXPECT_FALSE(SplitFrames(bad).error.empty());
  Bytes trailing = datagram;
  trailing.insert(trailing.end(), {2, 10, 1});  // a header cut short
  const SplitResult split = SplitFrames(trailing);
  EXPECT_EQ(split.frames.size(), 1u);
  EXPECT_FALSE(split.error.empty());
  bad = datagram;
  bad[6] = 0x80;  // a size of 2 GB
  EXPECT_FALSE(SplitFrames(bad).error.empty());
}

TEST(ArNetwork, SequenceWindowDropsDuplicatesAndLateFramesAndWraps) {
  SequenceWindow window;
  EXPECT_TRUE(window.Accept(127, 200));  // the first is always taken
  EXPECT_FALSE(window.Accept(127, 200));
  EXPECT_TRUE(window.Accept(127, 201));
  EXPECT_FALSE(window.Accept(127, 195));  // 6 behind
  EXPECT_FALSE(window.Accept(127, 191));  // 10 behind
  EXPECT_TRUE(window.Accept(127, 190));   // 11 behind: the drone started again
  EXPECT_TRUE(window.Accept(126, 5));     // buffers count apart
  window = SequenceWindow();
  EXPECT_TRUE(window.Accept(10, 255));
  EXPECT_TRUE(window.Accept(10, 0));  // wraps
  EXPECT_FALSE(window.Accept(10, 255));
}

// Every row of PROTOCOLS.md's command table: ids, argument layout, and the value decoded back.
struct Row {
  BebopCommand command;
  std::vector<ArgValue> args;
  Bytes expected;  // the exact payload
};

Bytes Le32(uint32_t v) {
  return {static_cast<uint8_t>(v), static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v >> 16),
          static_cast<uint8_t>(v >> 24)};
}
Bytes FloatBytes(float f) {
  uint32_t bits;
  std::memcpy(&bits, &f, 4);
  return Le32(bits);
}
Bytes DoubleBytes(double d) {
  uint64_t bits;
  std::memcpy(&bits, &d, 8);
  Bytes out;
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<uint8_t>(bits >> (8 * i)));
  return out;
}
Bytes Cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& part : parts) out.insert(out.end(), part.begin(), part.end());
  return out;
}

TEST(ArCommands, EveryTableRowEncodesAndDecodes) {
  const std::vector<Row> rows = {
      {BebopCommand::kFlatTrim, {}, {1, 0, 0, 0}},
      {BebopCommand::kTakeOff, {}, {1, 0, 1, 0}},
      {BebopCommand::kPcmd,
       {int64_t{1}, int64_t{-20}, int64_t{50}, int64_t{0}, int64_t{100}, int64_t{0x01020304}},
       Cat({{1, 0, 2, 0, 1, 0xec, 50, 0, 100}, Le32(0x01020304)})},
      {BebopCommand::kLanding, {}, {1, 0, 3, 0}},
      {BebopCommand::kEmergency, {}, {1, 0, 4, 0}},
      {BebopCommand::kFlyingStateChanged, {int64_t{2}}, Cat({{1, 4, 1, 0}, Le32(2)})},
      {BebopCommand::kPositionChanged,
       {48.85, 2.35, 500.0},
       Cat({{1, 4, 4, 0}, DoubleBytes(48.85), DoubleBytes(2.35), DoubleBytes(500)})},
      {BebopCommand::kSpeedChanged,
       {0.5, -1.25, 0.125},
       Cat({{1, 4, 5, 0}, FloatBytes(0.5f), FloatBytes(-1.25f), FloatBytes(0.125f)})},
      {BebopCommand::kAttitudeChanged,
       {0.0625, -0.5, 3.0},
       Cat({{1, 4, 6, 0}, FloatBytes(0.0625f), FloatBytes(-0.5f), FloatBytes(3.0f)})},
      {BebopCommand::kAltitudeChanged, {1.234}, Cat({{1, 4, 8, 0}, DoubleBytes(1.234)})},
      {BebopCommand::kCameraOrientationV2,
       {-10.0, 0.0},
       Cat({{1, 1, 1, 0}, FloatBytes(-10.0f), FloatBytes(0.0f)})},
      {BebopCommand::kVideoEnable, {int64_t{1}}, {1, 21, 0, 0, 1}},
      {BebopCommand::kVideoEnableChanged, {int64_t{0}}, Cat({{1, 22, 0, 0}, Le32(0)})},
      {BebopCommand::kAllStates, {}, {0, 4, 0, 0}},
      {BebopCommand::kAllStatesChanged, {}, {0, 5, 0, 0}},
      {BebopCommand::kAllSettings, {}, {0, 2, 0, 0}},
      {BebopCommand::kAllSettingsChanged, {}, {0, 3, 0, 0}},
      {BebopCommand::kCurrentDate,
       {std::string("2026-12-15")},
       Cat({{0, 4, 1, 0}, Bytes{'2', '0', '2', '6', '-', '1', '2', '-', '1', '5', 0}})},
      {BebopCommand::kCurrentTime,
       {std::string("T101500+0000")},
       Cat({{0, 4, 2, 0}, Bytes{'T', '1', '0', '1', '5', '0', '0', '+', '0', '0', '0', '0', 0}})},
      {BebopCommand::kBatteryStateChanged, {int64_t{87}}, {0, 5, 1, 0, 87}},
  };
  ASSERT_EQ(rows.size(), CommandTable().size());
  for (const Row& row : rows) {
    SCOPED_TRACE(Spec(row.command).name);
    const Bytes payload = EncodeCommand(row.command, row.args);
    EXPECT_EQ(payload, row.expected);
    const DecodeResult decoded = DecodeCommand(payload);
    ASSERT_EQ(decoded.status, DecodeStatus::kOk) << decoded.error;
    EXPECT_EQ(decoded.command->command, row.command);
    EXPECT_EQ(decoded.command->args, row.args);
  }
}

TEST(ArCommands, NodeBebopPcmdWithAFloatPsiDecodes) {
  // node-bebop 0.6.0 ends PCMD with a float psi of 0: the same 4 bytes as a u32 of 0.
  const Bytes payload = {1, 0, 2, 0, 1, 0, 30, 0, 0, 0, 0, 0, 0};
  const DecodeResult decoded = DecodeCommand(payload);
  ASSERT_EQ(decoded.status, DecodeStatus::kOk);
  EXPECT_EQ(decoded.command->Int(2), 30);
}

TEST(ArCommands, UnknownShortAndUnterminatedPayloadsAreTold) {
  EXPECT_EQ(DecodeCommand(Bytes{1, 4, 99, 0}).status, DecodeStatus::kUnknown);
  EXPECT_EQ(DecodeCommand(Bytes{1, 4}).status, DecodeStatus::kMalformed);
  EXPECT_EQ(DecodeCommand(Bytes{1, 4, 5, 0, 0, 0, 0}).status,
            DecodeStatus::kMalformed);  // speed cut short
  EXPECT_EQ(DecodeCommand(Bytes{0, 4, 1, 0, '2', '0'}).status, DecodeStatus::kMalformed);  // no NUL
  const Bytes longer = {0, 5, 1, 0, 55, 9, 9};  // extra bytes after the last argument
  ASSERT_EQ(DecodeCommand(longer).status, DecodeStatus::kOk);
  EXPECT_EQ(DecodeCommand(longer).command->Int(0), 55);
}

TEST(ArCommands, EncodingChecksArguments) {
  EXPECT_THROW(EncodeCommand(BebopCommand::kVideoEnable), std::invalid_argument);
  EXPECT_THROW(EncodeCommand(BebopCommand::kVideoEnable, {int64_t{256}}), std::invalid_argument);
  EXPECT_THROW(EncodeCommand(BebopCommand::kVideoEnable, {1.0}), std::invalid_argument);
  EXPECT_THROW(EncodeCommand(BebopCommand::kPcmd, {int64_t{0}, int64_t{-129}, int64_t{0},
                                                   int64_t{0}, int64_t{0}, int64_t{0}}),
               std::invalid_argument);
}

TEST(Discovery, ReadsTheDronesReplyAndNodeBebopsRequest) {
  std::string error;
  const auto reply = ParseDiscoveryReply(
      R"({ "status": 0, "c2d_port": 54321, "arstream_fragment_size": 65000, "arstream_fragment_maximum_number": 4,
           "arstream_max_ack_interval": -1, "arstream2_server_stream_port": 5004, "arstream2_server_control_port": 5005,
           "arstream2_max_packet_size": 1500, "arstream2_max_latency": 0, "arstream2_max_network_latency": 200,
           "arstream2_max_bitrate": 1500000, "arstream2_parameter_sets": "", "c2d_update_port": 51,
           "c2d_user_port": 21, "qos_mode": 1 })",
      error);
  ASSERT_TRUE(reply) << error;
  EXPECT_EQ(reply->c2d_port, 54321);
  EXPECT_EQ(reply->stream_port, 5004);
  EXPECT_EQ(reply->max_packet_size, 1500);
  EXPECT_EQ(reply->qos_mode, 1);
  const auto node_bebop = ParseDiscoveryRequest(
      R"({"controller_type":"computer","controller_name":"node-bebop","d2c_port":"43210"})", error);
  ASSERT_TRUE(node_bebop) << error;
  EXPECT_EQ(node_bebop->d2c_port, 43210);
  EXPECT_EQ(node_bebop->stream_port, 55004);  // not sent: the default
  DiscoveryRequest ours;
  ours.controller_name = "amaius \"test\"";
  const auto again = ParseDiscoveryRequest(FormatDiscoveryRequest(ours), error);
  ASSERT_TRUE(again) << error;
  EXPECT_EQ(again->controller_name, ours.controller_name);
  const auto formatted = ParseDiscoveryReply(FormatDiscoveryReply({.c2d_port = 40000}), error);
  ASSERT_TRUE(formatted) << error;
  EXPECT_EQ(formatted->c2d_port, 40000);
}

TEST(Discovery, RejectsWhatIsNotAFlatObjectOrLacksItsPorts) {
  std::string error;
  EXPECT_FALSE(ParseDiscoveryReply(R"({"status":0})", error));
  EXPECT_NE(error.find("c2d_port"), std::string::npos);
  EXPECT_FALSE(ParseDiscoveryReply(R"({"status":0,"c2d_port":70000})", error));
  EXPECT_FALSE(ParseDiscoveryReply(R"({"status":0,"c2d_port":"54321x"})", error));
  EXPECT_FALSE(ParseDiscoveryReply(R"({"status":0,"c2d_port":54321,"nested":{"a":1}})", error));
  EXPECT_FALSE(ParseDiscoveryReply(R"({"status":0,"c2d_port":54321} trailing)", error));
  EXPECT_FALSE(ParseDiscoveryReply(R"({"status":0,"c2d_port":54321)", error));
  EXPECT_FALSE(ParseDiscoveryReply(std::string(5000, ' ') + "{}", error));
  EXPECT_FALSE(ParseFlatJson("{\"a\":\"unterminated}").error.empty());
  EXPECT_TRUE(ParseFlatJson("{}").error.empty());
  EXPECT_FALSE(ParseFlatJson(R"({"a":"\u"zz"})").error.empty());  // \u wants four hex digits
  EXPECT_EQ(ParseFlatJson(R"({"a":"\u00e9"})").members.at("a"), "\\u00e9");
  // A request that parses formats to one that parses, however its names were escaped (found
  // by the fuzzer: escaping had doubled a 3.6 kB request past the limit).
  DiscoveryRequest wordy;
  wordy.controller_name = std::string(3000, '"');
  const auto cut = ParseDiscoveryRequest(FormatDiscoveryRequest(wordy), error);
  ASSERT_TRUE(cut) << error;
  EXPECT_EQ(cut->controller_name, std::string(256, '"'));
}

TEST(BebopNavdata, NedSpeedAndAttitudeBecomeAmaiusFrames) {
  BebopNavdata navdata;
  navdata.yaw_rad = M_PI / 2;  // heading east
  navdata.speed_east_m_s = 1.0;
  navdata.speed_down_m_s = -0.5;  // climbing
  navdata.pitch_rad = 0.1;        // nose up
  navdata.roll_rad = 0.05;        // right side down
  navdata.altitude_m = 1.5;
  navdata.flying_state = 3;
  const TelemetrySample sample = ToTelemetry(navdata, Timestamp{0});
  EXPECT_NEAR(sample.velocity_forward_m_s, 1.0, 1e-12);
  EXPECT_NEAR(sample.velocity_left_m_s, 0.0, 1e-12);
  EXPECT_NEAR(sample.velocity_up_m_s, 0.5, 1e-12);
  EXPECT_NEAR(sample.pitch_rad, -0.1, 1e-12);  // amaius: positive nose down
  EXPECT_NEAR(sample.roll_rad, 0.05, 1e-12);
  EXPECT_NEAR(sample.yaw_rad, -M_PI / 2, 1e-12);  // amaius: counter-clockwise from above
  EXPECT_EQ(sample.flying_state, FlyingState::kFlying);
  EXPECT_FALSE(sample.range_m);
  // Moving north while heading east is moving left.
  navdata.speed_east_m_s = 0;
  navdata.speed_north_m_s = 2.0;
  EXPECT_NEAR(ToTelemetry(navdata, Timestamp{0}).velocity_left_m_s, 2.0, 1e-12);
  // And back.
  const BebopNavdata again = ToBebopNavdata(ToTelemetry(navdata, Timestamp{0}));
  EXPECT_NEAR(again.speed_north_m_s, 2.0, 1e-12);
  EXPECT_NEAR(again.speed_east_m_s, 0.0, 1e-12);
  EXPECT_NEAR(again.pitch_rad, 0.1, 1e-12);
  EXPECT_NEAR(again.yaw_rad, M_PI / 2, 1e-12);
  EXPECT_EQ(again.flying_state, 3);
}

TEST(BebopNavdata, FlyingStatesMapBothWays) {
  for (int state = 0; state <= 8; ++state)
    EXPECT_NE(ToFlyingState(state), FlyingState::kUnknown) << state;
  EXPECT_EQ(ToFlyingState(42), FlyingState::kUnknown);
  for (FlyingState state : {FlyingState::kLanded, FlyingState::kTakingOff, FlyingState::kHovering,
                            FlyingState::kFlying, FlyingState::kLanding, FlyingState::kEmergency}) {
    EXPECT_EQ(ToFlyingState(ToBebopFlyingState(state)), state);
  }
}

}  // namespace
}  // namespace amaius

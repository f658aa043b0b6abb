// RTP H.264 packetisation both ways (RFC 6184: single NAL, STAP-A, FU-A), loss, reordering and
// bad packets.
#include "drivers/bebop/rtp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace amaius {
namespace {

using Bytes = std::vector<uint8_t>;

// An access unit: SPS, PPS and one slice of the given size, each with a 4-byte start code.
Bytes AccessUnit(size_t slice_bytes, uint8_t fill) {
  Bytes unit = {0, 0, 0,    1,    0x67, 0x42, 0x00, 0x1e, 0x95, 0, 0,
                0, 1, 0x68, 0xce, 0x38, 0x80, 0,    0,    0,    1, 0x65};
  for (size_t i = 0; i < slice_bytes; ++i) unit.push_back(static_cast<uint8_t>(fill + i % 200 + 1));
  return unit;
}

struct Collector {
  std::vector<Bytes> units;
  RtpDepacketizer depacketizer{[this](std::span<const uint8_t> unit, Timestamp) {
    units.emplace_back(unit.begin(), unit.end());
  }};
  void Feed(const Bytes& packet) { depacketizer.Feed(packet, Timestamp{0}); }
};

std::vector<Bytes> Packets(const std::vector<Bytes>& units, uint16_t& sequence) {
  std::vector<Bytes> packets;
  for (size_t i = 0; i < units.size(); ++i) {
    for (Bytes& packet :
         PacketizeAccessUnit(units[i], static_cast<uint32_t>(3000 * i), 0x1234, sequence, 1400)) {
      packets.push_back(std::move(packet));
    }
  }
  return packets;
}

TEST(Rtp, SmallUnitsGoAsOneStapAAndComeBackWhole) {
  uint16_t sequence = 65530;  // wraps during the test
  const Bytes unit = AccessUnit(100, 0);
  const auto packets = PacketizeAccessUnit(unit, 90000, 1, sequence, 1400);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(packets[0][12] & 0x1f, 24);  // STAP-A
  EXPECT_TRUE(packets[0][1] & 0x80);     // marker
  EXPECT_EQ(packets[0][1] & 0x7f, 96);
  Collector collector;
  collector.Feed(packets[0]);
  ASSERT_EQ(collector.units.size(), 1u);
  EXPECT_EQ(collector.units[0], unit);
}

TEST(Rtp, LargeSlicesGoAsFuAFragmentsAndSingleNalsAsThemselves) {
  uint16_t sequence = 0;
  const Bytes unit = AccessUnit(5000, 7);
  const auto packets = PacketizeAccessUnit(unit, 0, 1, sequence, 1400);
  ASSERT_GE(packets.size(), 5u);
  EXPECT_EQ(packets[0][12] & 0x1f, 24);    // SPS + PPS aggregated
  EXPECT_EQ(packets[1][12] & 0x1f, 28);    // then the slice in fragments
  EXPECT_TRUE(packets[1][13] & 0x80);      // start
  EXPECT_TRUE(packets.back()[13] & 0x40);  // end
  for (const Bytes& packet : packets) EXPECT_LE(packet.size(), 1400u);
  Collector collector;
  for (const Bytes& packet : packets) collector.Feed(packet);
  ASSERT_EQ(collector.units.size(), 1u);
  EXPECT_EQ(collector.units[0], unit);
  // A lone NAL unit that fits is sent as a single-NAL packet.
  const Bytes slice = {0, 0, 0, 1, 0x41, 1, 2, 3};
  const auto single = PacketizeAccessUnit(slice, 0, 1, sequence, 1400);
  ASSERT_EQ(single.size(), 1u);
  EXPECT_EQ(single[0][12], 0x41);
  collector.Feed(single[0]);
  EXPECT_EQ(collector.units.back(), slice);
}

TEST(Rtp, ThreeByteStartCodesSplitToo) {
  const Bytes stream = {0, 0, 1, 0x67, 1, 0, 0, 0, 1, 0x68, 2, 0, 0, 1, 0x65, 3, 4};
  const auto nals = SplitAnnexB(stream);
  ASSERT_EQ(nals.size(), 3u);
  EXPECT_EQ(Bytes(nals[0].begin(), nals[0].end()), (Bytes{0x67, 1}));
  EXPECT_EQ(Bytes(nals[2].begin(), nals[2].end()), (Bytes{0x65, 3, 4}));
}

bool IsPrefix(const Bytes& prefix, const Bytes& whole) {
  return prefix.size() < whole.size() && std::equal(prefix.begin(), prefix.end(), whole.begin());
}

TEST(Rtp, ALostPacketDamagesOnlyTheUnitItWasIn) {
  std::vector<Bytes> units;
  for (int i = 0; i < 6; ++i) units.push_back(AccessUnit(3000, static_cast<uint8_t>(i)));
  uint16_t sequence = 100;
  std::vector<Bytes> packets = Packets(units, sequence);
  const size_t per_unit = packets.size() / units.size();
  packets.erase(packets.begin() +
                static_cast<long>(2 * per_unit + 2));  // a middle fragment of unit 2's slice
  Collector collector;
  for (const Bytes& packet : packets) collector.Feed(packet);
  ASSERT_EQ(collector.units.size(), 6u);
  // Unit 2 comes with what arrived before the gap; the next comes whole, with no IDR wait.
  EXPECT_TRUE(IsPrefix(collector.units[2], units[2]));
  for (size_t i : {0, 1, 3, 4, 5}) EXPECT_EQ(collector.units[i], units[i]) << i;
  EXPECT_EQ(collector.depacketizer.stats().lost, 1u);
  EXPECT_EQ(collector.depacketizer.stats().units_damaged, 1u);
  EXPECT_EQ(collector.depacketizer.stats().units, 5u);
}

TEST(Rtp, ALostMarkerPacketDamagesBothUnitsAroundIt) {
  std::vector<Bytes> units = {AccessUnit(3000, 1), AccessUnit(3000, 2), AccessUnit(3000, 3),
                              AccessUnit(3000, 4)};
  uint16_t sequence = 0;
  std::vector<Bytes> packets = Packets(units, sequence);
  const size_t per_unit = packets.size() / units.size();
  packets.erase(packets.begin() + static_cast<long>(per_unit - 1));  // unit 0's last packet
  Collector collector;
  for (const Bytes& packet : packets) collector.Feed(packet);
  // Unit 0 lost its end; unit 1 cannot be told whole from the gap alone, so it counts damaged.
  ASSERT_EQ(collector.units.size(), 4u);
  EXPECT_TRUE(IsPrefix(collector.units[0], units[0]));
  EXPECT_EQ(collector.depacketizer.stats().units_damaged, 2u);
  EXPECT_EQ(collector.units[2], units[2]);
  EXPECT_EQ(collector.units[3], units[3]);
}

TEST(Rtp, ReorderedPacketsArePutBackInSequence) {
  std::vector<Bytes> units;
  for (int i = 0; i < 5; ++i) units.push_back(AccessUnit(4000, static_cast<uint8_t>(i)));
  uint16_t sequence = 65500;
  std::vector<Bytes> packets = Packets(units, sequence);
  for (size_t i = 1; i + 3 < packets.size(); i += 4)
    std::swap(packets[i], packets[i + 2]);  // out of order
  Collector collector;
  for (const Bytes& packet : packets) collector.Feed(packet);
  EXPECT_EQ(collector.units, units);
  EXPECT_GT(collector.depacketizer.stats().reordered, 0u);
  EXPECT_EQ(collector.depacketizer.stats().lost, 0u);
}

TEST(Rtp, DuplicatesAndLatePacketsAreDropped) {
  std::vector<Bytes> units = {AccessUnit(3000, 1), AccessUnit(3000, 2)};
  uint16_t sequence = 0;
  std::vector<Bytes> packets = Packets(units, sequence);
  std::vector<Bytes> shuffled;
  for (const Bytes& packet : packets) {
    shuffled.push_back(packet);
    shuffled.push_back(packet);  // every packet twice
  }
  Collector collector;
  for (const Bytes& packet : shuffled) collector.Feed(packet);
  ASSERT_EQ(collector.units.size(), 2u);
  EXPECT_EQ(collector.units[1], units[1]);
  EXPECT_EQ(collector.depacketizer.stats().late, packets.size());
  EXPECT_EQ(collector.depacketizer.stats().units_damaged, 0u);
  EXPECT_EQ(collector.depacketizer.stats().lost, 0u);
}

TEST(Rtp, BadPacketsAreCountedNotTrusted) {
  Collector collector;
  collector.Feed({0x80, 96});                                      // shorter than a header
  collector.Feed({0x40, 96, 0, 1, 0, 0, 0, 0, 0, 0, 0, 1, 0x41});  // version 1
  collector.Feed({0x8f, 96, 0, 2, 0, 0, 0, 0, 0, 0, 0, 1, 0x41});  // 15 CSRCs announced, none there
  collector.Feed({0x90, 96, 0, 3, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0xff,
                  0xff});  // extension longer than the packet
  collector.Feed(
      {0xa0, 0xe0, 0, 4, 0, 0, 0, 0, 0, 0, 0, 1, 0x41, 200});  // padding longer than the packet
  collector.Feed({0x80, 0xe0, 0, 5, 0, 0, 0, 0, 0, 0, 0, 1, 24, 0x00, 0x09,
                  0x41});  // STAP-A size past the end
  EXPECT_GE(collector.depacketizer.stats().malformed, 5u);
  EXPECT_TRUE(collector.units.empty());
  // And a good unit after them still comes through.
  uint16_t sequence = 6;
  for (const Bytes& packet : PacketizeAccessUnit(AccessUnit(10, 0), 9, 1, sequence, 1400))
    collector.Feed(packet);
  EXPECT_EQ(collector.units.size(), 1u);
}

TEST(Rtp, RandomBytesNeverGrowAUnitPastItsLimit) {
  std::mt19937 rng(5);
  Collector collector;
  for (int i = 0; i < 20000; ++i) {
    Bytes packet(13 + rng() % 1400);
    for (uint8_t& b : packet) b = static_cast<uint8_t>(rng());
    packet[0] = static_cast<uint8_t>(0x80 | (packet[0] & 0x3f));
    packet[12] = static_cast<uint8_t>(28 | (packet[12] & 0xe0));  // mostly FU-A fragments
    collector.Feed(packet);
  }
  for (const Bytes& unit : collector.units) EXPECT_LE(unit.size(), RtpDepacketizer::kMaxUnitBytes);
}

TEST(Rtcp, ReceiverReportsCountLossAcrossTheSequenceWrap) {
  std::vector<Bytes> units;
  for (int i = 0; i < 10; ++i) units.push_back(AccessUnit(3000, static_cast<uint8_t>(i)));
  uint16_t sequence = 65520;
  std::vector<Bytes> packets = Packets(units, sequence);
  Collector collector;
  EXPECT_FALSE(collector.depacketizer.Report(7));  // nothing arrived yet
  for (size_t i = 0; i < packets.size(); ++i) {
    if (i != 5 && i != 30) collector.Feed(packets[i]);  // two lost, one of them after the wrap
  }
  const auto report = collector.depacketizer.Report(7);
  ASSERT_TRUE(report);
  EXPECT_EQ(report->reporter_ssrc, 7u);
  EXPECT_EQ(report->source_ssrc, 0x1234u);
  EXPECT_EQ(report->cumulative_lost, 2);
  EXPECT_EQ(report->extended_highest_sequence,
            65536u + static_cast<uint16_t>(65520 + packets.size() - 1));
  EXPECT_EQ(report->fraction_lost, 2 * 256 / packets.size());
  EXPECT_EQ(collector.depacketizer.Report(7)->fraction_lost, 0);  // nothing new since
  // On the wire and back.
  const auto parsed = ParseReceiverReport(FormatReceiverReport(*report));
  ASSERT_TRUE(parsed);
  EXPECT_EQ(parsed->cumulative_lost, 2);
  EXPECT_EQ(parsed->extended_highest_sequence, report->extended_highest_sequence);
  ReceptionReport negative = *report;
  negative.cumulative_lost = -3;  // duplicates can make it negative
  EXPECT_EQ(ParseReceiverReport(FormatReceiverReport(negative))->cumulative_lost, -3);
  EXPECT_FALSE(ParseReceiverReport(Bytes{0x81, 201, 0, 7, 1, 2}));  // cut short
  EXPECT_FALSE(ParseReceiverReport(Bytes{0x80, 200, 0, 0}));        // a sender report only
}

}  // namespace
}  // namespace amaius

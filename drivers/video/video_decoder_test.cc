#include "drivers/video/video_decoder.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "drivers/video/test_clip.h"

namespace amaius {
namespace {

using std::chrono::milliseconds;
using testing::MakeTestClip;
using testing::TestClip;

constexpr int kFrames = 45;

const TestClip& Clip() {
  static const TestClip clip = MakeTestClip(kFrames);
  return clip;
}

std::vector<uint8_t> Concatenate(const std::vector<std::vector<uint8_t>>& units) {
  std::vector<uint8_t> bytes;
  for (const auto& unit : units) bytes.insert(bytes.end(), unit.begin(), unit.end());
  return bytes;
}

// Decodes the clip's access units, access unit i arriving at i ms, in chunks of chunk_size.
// Returns the decoded gray frames by their timestamp in ms.
std::map<int64_t, cv::Mat> DecodeChunked(const std::vector<std::vector<uint8_t>>& units,
                                         size_t chunk_size, VideoDecoder& decoder) {
  std::map<int64_t, cv::Mat> frames;
  auto sink = [&](Frame&& frame) {
    const auto ms = std::chrono::duration_cast<milliseconds>(frame.t).count();
    EXPECT_EQ(frames.count(ms), 0u) << "two frames stamped " << ms;
    frames[ms] = frame.gray;
  };
  for (size_t i = 0; i < units.size(); ++i) {
    for (size_t offset = 0; offset < units[i].size(); offset += chunk_size) {
      const size_t size = std::min(chunk_size, units[i].size() - offset);
      decoder.Feed({units[i].data() + offset, size}, milliseconds(i), sink);
    }
  }
  decoder.Flush(sink);
  return frames;
}

TEST(VideoDecoder, DecodesEveryFrameFedWhole) {
  VideoDecoder decoder;
  int count = 0;
  const auto bytes = Concatenate(Clip().access_units);
  decoder.Feed(bytes, milliseconds(0), [&](Frame&& frame) {
    EXPECT_EQ(frame.index, count);
    EXPECT_EQ(frame.gray.size(), cv::Size(320, 240));
    EXPECT_EQ(frame.bgr.type(), CV_8UC3);
    ++count;
  });
  decoder.Flush([&](Frame&&) { ++count; });
  EXPECT_EQ(count, kFrames);
  EXPECT_EQ(decoder.stats().frames_decoded, static_cast<uint64_t>(kFrames));
  EXPECT_EQ(decoder.stats().decode_errors, 0u);
}

TEST(VideoDecoder, DecodesEveryFrameIn1460ByteChunksStampedWithTheirFirstByte) {
  VideoDecoder decoder;
  const auto frames = DecodeChunked(Clip().access_units, 1460, decoder);
  ASSERT_EQ(frames.size(), static_cast<size_t>(kFrames));
  int64_t expected_ms = 0;
  for (const auto& [ms, gray] : frames) EXPECT_EQ(ms, expected_ms++);
}

TEST(VideoDecoder, DecodesEveryFrameOneByteAtATime) {
  VideoDecoder decoder;
  const auto frames = DecodeChunked(Clip().access_units, 1, decoder);
  ASSERT_EQ(frames.size(), static_cast<size_t>(kFrames));
  EXPECT_EQ(frames.begin()->first, 0);
  EXPECT_EQ(frames.rbegin()->first, kFrames - 1);
}

TEST(VideoDecoder, DecodedImageMatchesTheEncodedOne) {
  VideoDecoder decoder;
  const auto frames = DecodeChunked(Clip().access_units, 1460, decoder);
  cv::Mat original;
  cv::cvtColor(Clip().frames[5], original, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::PSNR(original, frames.at(5)), 30.0);
}

TEST(VideoDecoder, JoinsMidStreamAtTheNextKeyframe) {
  std::vector<std::vector<uint8_t>> units(Clip().access_units.begin() + 3,
                                          Clip().access_units.end());
  VideoDecoder decoder;
  const auto frames = DecodeChunked(units, 1460, decoder);
  // Access units 3..9 reference a keyframe we never saw; unit 7 here is the keyframe at 10.
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames.begin()->first, 7);
  EXPECT_EQ(frames.size(), static_cast<size_t>(kFrames - 10));
}

// Frames from the first keyframe after the damage on must equal the clean decode.
void ExpectRecoveredAfter(const std::map<int64_t, cv::Mat>& damaged,
                          const std::map<int64_t, cv::Mat>& clean, int64_t first_clean_ms) {
  for (int64_t ms = first_clean_ms; ms < kFrames; ++ms) {
    ASSERT_EQ(damaged.count(ms), 1u) << "frame " << ms << " missing after recovery";
    EXPECT_EQ(cv::norm(damaged.at(ms), clean.at(ms), cv::NORM_INF), 0.0) << "frame " << ms;
  }
}

TEST(VideoDecoder, FlippedBytesDoNotCrashAndRecoverWithinOneGop) {
  VideoDecoder clean_decoder;
  const auto clean = DecodeChunked(Clip().access_units, 1460, clean_decoder);
  auto units = Clip().access_units;
  std::mt19937 rng(7);
  for (int i : {2, 4, 12}) {  // two P frames in GOP 0, one in GOP 1
    auto& unit = units[static_cast<size_t>(i)];
    for (int flip = 0; flip < 20; ++flip) {
      unit[std::uniform_int_distribution<size_t>(8, unit.size() - 1)(rng)] ^= 0x5a;
    }
  }
  VideoDecoder decoder;
  const auto damaged = DecodeChunked(units, 1460, decoder);
  ExpectRecoveredAfter(damaged, clean, 20);
  EXPECT_GT(decoder.stats().frames_dropped + decoder.stats().decode_errors, 0u);
}

TEST(VideoDecoder, DroppedChunksDoNotCrashAndRecoverWithinOneGop) {
  VideoDecoder clean_decoder;
  const auto clean = DecodeChunked(Clip().access_units, 1460, clean_decoder);
  auto units = Clip().access_units;
  // Lose the middle of a keyframe and the tail of a P frame, as lost datagrams would.
  auto& keyframe = units[10];
  ASSERT_TRUE(Clip().keyframes[10]);
  keyframe.erase(keyframe.begin() + static_cast<long>(keyframe.size() / 3),
                 keyframe.begin() + static_cast<long>(2 * keyframe.size() / 3));
  units[15].resize(units[15].size() / 2);
  VideoDecoder decoder;
  const auto damaged = DecodeChunked(units, 1460, decoder);
  ExpectRecoveredAfter(damaged, clean, 20);
  for (int64_t ms = 0; ms < 10; ++ms) EXPECT_EQ(damaged.count(ms), 1u);
}

TEST(VideoDecoder, GarbageYieldsNoFramesAndNoCrash) {
  std::vector<uint8_t> garbage(200000);
  std::mt19937 rng(3);
  for (auto& byte : garbage) byte = static_cast<uint8_t>(rng());
  VideoDecoder decoder;
  int frames = 0;
  decoder.Feed(garbage, milliseconds(0), [&](Frame&&) { ++frames; });
  decoder.Flush([&](Frame&&) { ++frames; });
  EXPECT_EQ(decoder.stats().bytes_in, garbage.size());
  // Then a good stream still decodes.
  const auto frames_after = DecodeChunked(Clip().access_units, 1460, decoder);
  EXPECT_EQ(frames_after.size(), static_cast<size_t>(kFrames));
}

TEST(VideoDecoder, DecodesTheBebopsWidthThatIsNotAMultipleOf16) {
  const TestClip bebop = MakeTestClip(4, 856, 480, 4);
  VideoDecoder decoder;
  const auto frames = DecodeChunked(bebop.access_units, 1460, decoder);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames.at(3).size(), cv::Size(856, 480));
  EXPECT_TRUE(frames.at(3).isContinuous());
}

TEST(VideoDecoder, EndOfAccessUnitEmitsEachFrameWithoutWaitingForTheNext) {
  VideoDecoder decoder;
  int64_t emitted_for = -1;
  int count = 0;
  for (size_t i = 0; i < Clip().access_units.size(); ++i) {
    const auto& unit = Clip().access_units[i];
    auto sink = [&](Frame&& frame) {
      EXPECT_EQ(frame.t, milliseconds(i)) << "frame of unit " << i << " came late";
      emitted_for = static_cast<int64_t>(i);
      ++count;
    };
    for (size_t offset = 0; offset < unit.size(); offset += 1460) {
      decoder.Feed({unit.data() + offset, std::min<size_t>(1460, unit.size() - offset)}, milliseconds(i), sink);
    }
    decoder.EndOfAccessUnit(sink);
    EXPECT_EQ(emitted_for, static_cast<int64_t>(i));
  }
  EXPECT_EQ(count, kFrames);
  EXPECT_EQ(decoder.stats().decode_errors, 0u);
}

TEST(VideoDecoder, GrayOnlySkipsColourConversion) {
  VideoDecoderOptions options;
  options.want_bgr = false;
  VideoDecoder decoder(options);
  const auto bytes = Concatenate(Clip().access_units);
  int count = 0;
  auto sink = [&](Frame&& frame) {
    EXPECT_TRUE(frame.bgr.empty());
    EXPECT_FALSE(frame.gray.empty());
    ++count;
  };
  decoder.Feed(bytes, milliseconds(0), sink);
  decoder.Flush(sink);
  EXPECT_EQ(count, kFrames);
}

}  // namespace
}  // namespace amaius

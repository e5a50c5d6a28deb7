// The CyberGlove protocol (teleop::gloves, docs/cyberglove.md): frames, records, replies and
// the channel map. Expected bytes are written out by hand from the documented format.

#include "teleop/gloves/cyberglove.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <set>
#include <vector>

#include "teleop/core/error.hpp"

namespace teleop::gloves {
namespace {

using Bytes = std::vector<std::uint8_t>;

/// A record as the glove sends it: header, sensors 1..N (sensor i = i + 1), status, NUL.
Bytes record(char header, int sensors, std::uint8_t status = 0x81) {
  Bytes b{static_cast<std::uint8_t>(header)};
  for (int i = 0; i < sensors; ++i) b.push_back(static_cast<std::uint8_t>(i + 1));
  b.push_back(status);
  b.push_back(kNul);
  return b;
}

std::vector<Bytes> split(const Bytes& stream) {
  FrameSplitter s;
  std::vector<Bytes> frames;
  s.feed(stream, frames);
  return frames;
}

TEST(FrameSplitter, SplitsAtEachNulAndKeepsAPartialFrameForTheNextFeed) {
  FrameSplitter s;
  std::vector<Bytes> frames;
  const Bytes a = record('S', 22);
  s.feed(std::span(a).first(10), frames);
  EXPECT_TRUE(frames.empty());
  s.feed(std::span(a).subspan(10), frames);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], Bytes(a.begin(), a.end() - 1));
}

TEST(FrameSplitter, DropsARunLongerThanAnyFrameUpToTheNextNul) {
  Bytes noise(100, 0x55);
  const Bytes good = record('S', 22);
  noise.insert(noise.end(), {0x00});
  noise.insert(noise.end(), good.begin(), good.end());
  FrameSplitter s;
  std::vector<Bytes> frames;
  s.feed(noise, frames);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(s.overlong(), 1u);
  EXPECT_TRUE(parse_record(frames[0], 22, true).record.has_value());
}

TEST(ParseRecord, ReadsSensorsAndStatusInTheGlovesOrder) {
  const std::vector<Bytes> f = split(record('G', 18, 0x83));
  ASSERT_EQ(f.size(), 1u);
  const RecordParse p = parse_record(f[0], 18, true);
  ASSERT_TRUE(p.record.has_value());
  std::vector<std::uint8_t> expected(18);
  std::iota(expected.begin(), expected.end(), std::uint8_t{1});
  EXPECT_EQ(p.record->sensors, expected);
  EXPECT_EQ(p.record->status, 0x83);
  EXPECT_TRUE(p.record->glove_in());
}

TEST(ParseRecord, RefusesAnotherHeaderAnotherLengthAndAnUnknownTail) {
  Bytes f = record('S', 22);
  f.pop_back();  // the NUL
  // 22 sensors where 18 are expected: four bytes too many, not "e" pairs.
  EXPECT_FALSE(parse_record(f, 18, true).record.has_value());
  EXPECT_EQ(parse_record(f, 21, true).problem, FrameProblem::kLength);
  Bytes other = f;
  other[0] = 'X';
  EXPECT_EQ(parse_record(other, 22, true).problem, FrameProblem::kHeader);
  Bytes shorter(f.begin(), f.end() - 3);
  EXPECT_EQ(parse_record(shorter, 22, true).problem, FrameProblem::kLength);
  Bytes tail = f;
  tail.insert(tail.end(), {'x', 'g'});
  EXPECT_EQ(parse_record(tail, 22, true).problem, FrameProblem::kTail);
  EXPECT_EQ(parse_record(Bytes{}, 22, true).problem, FrameProblem::kHeader);
}

TEST(ParseRecord, AGloveOutOfItsUnitIsSeenInTheStatusByteAndInAnEgTail) {
  Bytes f = record('S', 22, 0x80);  // bit 0 clear: not plugged in
  f.pop_back();
  const RecordParse out = parse_record(f, 22, true);
  ASSERT_TRUE(out.record.has_value());
  EXPECT_FALSE(out.record->glove_in());
  Bytes eg = record('S', 22, 0x81);
  eg.pop_back();
  eg.insert(eg.end(), {'e', 'g'});
  const RecordParse tail = parse_record(eg, 22, true);
  ASSERT_TRUE(tail.record.has_value());
  EXPECT_TRUE(tail.record->glove_error);
  EXPECT_FALSE(tail.record->glove_in());
}

TEST(ParseRecord, ALostByteOrASpuriousNulSpoilsOnlyTheRecordsAroundIt) {
  Bytes stream;
  for (int i = 0; i < 3; ++i) {
    const Bytes r = record('S', 22);
    stream.insert(stream.end(), r.begin(), r.end());
  }
  Bytes lost = stream;
  lost.erase(lost.begin() + 5);  // a sensor byte of the first record lost
  Bytes nul = stream;
  nul[24 + 7] = kNul;  // line noise: a NUL inside the second record
  for (const Bytes& s : {lost, nul}) {
    int good = 0, bad = 0;
    for (const Bytes& f : split(s)) (parse_record(f, 22, true).record ? good : bad)++;
    EXPECT_EQ(good, 2);
    EXPECT_GE(bad, 1);
  }
}

TEST(Replies, QueryReplySetReplyAndErrors) {
  const Bytes q{'?', 'S', 22};
  ASSERT_TRUE(parse_query_reply(q, 'S', 1).has_value());
  EXPECT_EQ((*parse_query_reply(q, 'S', 1))[0], 22);
  EXPECT_FALSE(parse_query_reply(q, 'G', 1).has_value());
  EXPECT_FALSE(parse_query_reply(Bytes{'?', 'S'}, 'S', 1).has_value());
  EXPECT_TRUE(is_set_reply(Bytes{'U'}, 'U'));
  EXPECT_FALSE(is_set_reply(Bytes{'U', 1}, 'U'));
  EXPECT_EQ(error_reply(Bytes{'e', '?'}), '?');
  EXPECT_EQ(error_reply(Bytes{'?', 'G', 'e', 'g'}), 'g');
  EXPECT_FALSE(error_reply(Bytes{'?', 'G', 3}).has_value());
  EXPECT_EQ(error_meaning('g'), "glove not plugged into its interface unit");
}

TEST(Commands, TheSamplePeriodIsW1TimesW2Over115200HighByteFirst) {
  // 100 Hz: 1152 ticks, w2 = 1 (the sources' own example).
  EXPECT_EQ(stream_period_command(100.0), (Bytes{'T', 0x04, 0x80, 0x00, 0x01}));
  EXPECT_DOUBLE_EQ(stream_rate_hz(100.0), 100.0);
  // 1 Hz: 115200 ticks do not fit one word: w2 = 2, w1 = 57600.
  EXPECT_EQ(stream_period_command(1.0), (Bytes{'T', 0xE1, 0x00, 0x00, 0x02}));
  EXPECT_NEAR(stream_rate_hz(149.0), 115200.0 / 773.0, 1e-9);
  EXPECT_EQ(query_command('S'), (Bytes{'?', 'S'}));
  EXPECT_EQ(set_command('U', 1), (Bytes{'U', 1}));
}

TEST(Commands, TheLinesCapacityIsItsBaudOverTenBitsTimesTheRecordsBytes) {
  // A 22-sensor record: 'G', 22 sensor bytes, the status byte, the NUL.
  EXPECT_EQ(record_bytes(22), 25u);
  EXPECT_EQ(record_bytes(18), 21u);
  EXPECT_DOUBLE_EQ(line_record_rate_hz(115200, 22), 460.8);
  EXPECT_DOUBLE_EQ(line_record_rate_hz(9600, 22), 38.4);
  // 38400 baud carries the highest rate the configuration takes (150 Hz) from a 22-sensor
  // glove; 19200 does not.
  EXPECT_GT(line_record_rate_hz(38400, 22), 150.0);
  EXPECT_LT(line_record_rate_hz(19200, 22), 150.0);
}

TEST(ChannelMap, The22SensorMapUsesEverySensorOnce) {
  const ChannelMap m = default_channel_map(22);
  EXPECT_EQ(check_channel_map(m, 22), "");
  std::set<int> used(m.begin(), m.end());
  EXPECT_EQ(used.size(), 22u);
  // Paper 1's channels (docs/mapping.md) from the glove's order: thumb rotation feeds S_B^T
  // (channel 2), index MCP/PIP/DIP feed 6/7/8, the middle-index abduction feeds 9.
  EXPECT_EQ(m[2], 0);
  EXPECT_EQ(m[6], 4);
  EXPECT_EQ(m[7], 5);
  EXPECT_EQ(m[8], 6);
  EXPECT_EQ(m[9], 10);
  EXPECT_EQ(m[21], 20);
}

TEST(ChannelMap, The18SensorGloveHasNoDistalSensorsAndGivesSamplesOfItsOwnModel) {
  const ChannelMap m = default_channel_map(18);
  EXPECT_EQ(check_channel_map(m, 18), "");
  for (const std::size_t c : {8u, 12u, 16u, 20u}) EXPECT_EQ(m[c], -1) << c;
  EXPECT_EQ(channel_map_model(m), GloveKind::kCyberGloveRaw18);
  EXPECT_EQ(channel_map_model(default_channel_map(22)), GloveKind::kCyberGloveRaw22);
  CyberGloveRecord r;
  for (int i = 0; i < 18; ++i) r.sensors.push_back(static_cast<std::uint8_t>(100 + i));
  const std::vector<double> ch = to_channels(r, m);
  // 18 values, channel k of kRaw18Channels each: no placeholder for the absent four.
  ASSERT_EQ(ch.size(), 18u);
  EXPECT_EQ(check_glove_values(GloveKind::kCyberGloveRaw18, ch), "");
  EXPECT_EQ(ch[7], 105.0);  // channel 7, index PIP, is the 18-sensor glove's sensor 5
  EXPECT_EQ(ch[8], 108.0);  // channel 9 (8 is absent), middle-index abduction: sensor 8
  EXPECT_EQ(ch[9], 106.0);  // channel 10, middle MCP: sensor 6
  for (std::size_t k = 0; k < ch.size(); ++k) {
    EXPECT_EQ(ch[k], 100.0 + m[kRaw18Channels[k]]) << k;
  }
}

TEST(ChannelMap, OnlyAllFourDipChannelsMayBeAbsent) {
  ChannelMap m = default_channel_map(22);
  m[3] = -1;
  EXPECT_EQ(check_channel_map(m, 22),
            "channel 3 is -1 (absent), but only the DIP channels 8, 12, 16 and 20 may be (a "
            "glove without them is cyberglove_raw18)");
  m = default_channel_map(22);
  m[8] = -1;
  EXPECT_EQ(check_channel_map(m, 22),
            "1 of the DIP channels 8, 12, 16 and 20 are -1 (absent): all four or none");
  for (const std::size_t c : kRaw18Absent) m[c] = -1;
  EXPECT_EQ(check_channel_map(m, 22), "") << "a 22-sensor glove whose DIP sensors are not used";
  EXPECT_EQ(channel_map_model(m), GloveKind::kCyberGloveRaw18);
}

TEST(ChannelMap, RefusesAnotherCountASensorTheGloveLacksAndASensorUsedTwice) {
  EXPECT_THROW((void)default_channel_map(14), Error);
  ChannelMap m = default_channel_map(22);
  EXPECT_NE(check_channel_map(m, 18).find("sensors 0..17"), std::string::npos);
  m[0] = m[1];
  EXPECT_NE(check_channel_map(m, 22).find("feeds two channels"), std::string::npos);
}

}  // namespace
}  // namespace teleop::gloves

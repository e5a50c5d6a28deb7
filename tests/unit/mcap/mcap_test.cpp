// The MCAP writer and reader: a file reads back exactly, a file cut at any byte reads up to its
// last whole record and says so, and damaged files are refused by offset, never a crash.

#include "teleop/mcap/mcap.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "teleop/core/error.hpp"

namespace teleop::mcap {
namespace {

namespace fs = std::filesystem;

std::string fresh_file(const std::string& name) {
  const std::string path =
      ::testing::TempDir() + "/mcap_" + std::to_string(::getpid()) + "_" + name + ".mcap";
  fs::remove(path);
  return path;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Sent {
  std::uint16_t channel;
  std::uint32_t sequence;
  std::uint64_t log_time;
  std::uint64_t publish_time;
  std::string data;
};

/// Writes `n` messages of random sizes on two channels, flushing every `flush_every`.
std::vector<Sent> write_file(const std::string& path, int n, std::size_t chunk_size,
                             int flush_every, int seed = 42) {
  std::mt19937 rng(seed);
  WriterOptions o;
  o.library = "teleop-dds test";
  o.chunk_size = chunk_size;
  o.sync = false;
  Writer w(path, o);
  const auto s1 = w.add_schema("teleop::A", "omgidl", "module teleop { struct A { long x; }; };");
  const auto c1 = w.add_channel(s1, "teleop/a", "cdr", {{"k", "v"}});
  w.add_metadata("teleop-session", {{"host", "h"}, {"domain", "7"}});
  std::vector<Sent> sent;
  std::uint16_t c2 = 0;
  for (int i = 0; i < n; ++i) {
    if (i == n / 3) {
      const auto s2 =
          w.add_schema("teleop::B", "omgidl", "module teleop { struct B { double y; }; };");
      c2 = w.add_channel(s2, "teleop/b", "cdr");
    }
    Sent s;
    s.channel = (c2 != 0 && i % 2 == 0) ? c2 : c1;
    s.sequence = static_cast<std::uint32_t>(i);
    s.log_time = 1'000'000'000ULL + static_cast<std::uint64_t>(i) * 10'000'000ULL;
    s.publish_time = s.log_time - 1000;
    s.data.resize(std::uniform_int_distribution<std::size_t>(0, 40)(rng));
    for (char& ch : s.data) ch = static_cast<char>(rng());
    w.write(s.channel, s.sequence, s.log_time, s.publish_time, s.data);
    sent.push_back(s);
    if (flush_every > 0 && (i + 1) % flush_every == 0) w.flush();
  }
  w.close();
  return sent;
}

TEST(McapWriter, WritesAFileThatReadsBackExactlyWithItsIndex) {
  const std::string path = fresh_file("round_trip");
  const auto sent = write_file(path, 200, 256, 17);
  std::vector<Sent> got;
  const ReadReport r = read(path, [&](const MessageView& m) {
    got.push_back({m.channel->id, m.sequence, m.log_time, m.publish_time, std::string(m.data)});
  });
  EXPECT_TRUE(r.complete);
  EXPECT_FALSE(r.cut.has_value());
  EXPECT_EQ(r.library, "teleop-dds test");
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(got[i].channel, sent[i].channel) << i;
    EXPECT_EQ(got[i].sequence, sent[i].sequence) << i;
    EXPECT_EQ(got[i].log_time, sent[i].log_time) << i;
    EXPECT_EQ(got[i].publish_time, sent[i].publish_time) << i;
    EXPECT_EQ(got[i].data, sent[i].data) << i;
  }
  ASSERT_EQ(r.schemas.size(), 2U);
  EXPECT_EQ(r.schemas.at(1).name, "teleop::A");
  EXPECT_EQ(r.schemas.at(2).encoding, "omgidl");
  ASSERT_EQ(r.channels.size(), 2U);
  EXPECT_EQ(r.channels.at(1).topic, "teleop/a");
  EXPECT_EQ(r.channels.at(1).metadata, (KeyValues{{"k", "v"}}));
  EXPECT_EQ(r.channels.at(2).message_encoding, "cdr");
  ASSERT_EQ(r.metadata.size(), 1U);
  EXPECT_EQ(r.metadata[0].name, "teleop-session");
  ASSERT_TRUE(r.statistics.has_value());
  EXPECT_EQ(r.statistics->message_count, 200U);
  EXPECT_EQ(r.statistics->message_start_time, sent.front().log_time);
  EXPECT_EQ(r.statistics->message_end_time, sent.back().log_time);
  EXPECT_GT(r.chunks, 10U);  // 256-byte chunks and a flush every 17 messages
  EXPECT_EQ(r.chunk_indexes.size(), r.chunks);
  EXPECT_EQ(r.read_bytes, fs::file_size(path));
}

TEST(McapWriter, ChunkIndexAndMessageIndexesLocateEveryMessage) {
  const std::string path = fresh_file("seek");
  const auto sent = write_file(path, 60, 200, 0);
  const std::string bytes = slurp(path);
  const ReadReport r = read_bytes(bytes, "seek", nullptr);
  ASSERT_TRUE(r.complete);
  std::size_t located = 0;
  for (const ChunkIndex& ci : r.chunk_indexes) {
    ASSERT_EQ(static_cast<unsigned char>(bytes[ci.chunk_start_offset]), 0x06);
    // The chunk's records start after opcode, length and its 8+8+8+4+4+0+8 bytes of fields.
    const std::size_t records = ci.chunk_start_offset + 9 + 40;
    for (const auto& [channel, offset] : ci.message_index_offsets) {
      ASSERT_EQ(static_cast<unsigned char>(bytes[offset]), 0x07);
      std::uint32_t n = 0;
      std::memcpy(&n, bytes.data() + offset + 9 + 2, 4);
      for (std::uint32_t k = 0; k < n / 16; ++k) {
        std::uint64_t log_time = 0;
        std::uint64_t at = 0;
        std::memcpy(&log_time, bytes.data() + offset + 9 + 6 + k * 16, 8);
        std::memcpy(&at, bytes.data() + offset + 9 + 6 + k * 16 + 8, 8);
        const std::size_t msg = records + at;
        ASSERT_EQ(static_cast<unsigned char>(bytes[msg]), 0x05);
        std::uint16_t ch = 0;
        std::uint64_t t = 0;
        std::memcpy(&ch, bytes.data() + msg + 9, 2);
        std::memcpy(&t, bytes.data() + msg + 9 + 6, 8);
        EXPECT_EQ(ch, channel);
        EXPECT_EQ(t, log_time);
        ++located;
      }
    }
  }
  EXPECT_EQ(located, sent.size());
  // The footer names the summary, and the last 8 bytes are the magic.
  ASSERT_GE(bytes.size(), 8U + 29U);
  EXPECT_EQ(std::memcmp(bytes.data() + bytes.size() - 8, kMagic.data(), 8), 0);
  EXPECT_EQ(static_cast<unsigned char>(bytes[bytes.size() - 8 - 29]), 0x02);
}

TEST(McapReader, FileCutAtEveryByteReadsExactlyTheWholeRecordsBeforeTheCut) {
  const std::string path = fresh_file("cut");
  const auto sent = write_file(path, 24, 120, 5);
  const std::string bytes = slurp(path);
  // Where each message's chunk ends, from the whole file's own read.
  std::vector<std::uint64_t> chunk_end;
  std::map<std::uint64_t, std::uint64_t> lengths;
  const ReadReport whole = read_bytes(
      bytes, "whole", [&](const MessageView& m) { chunk_end.push_back(m.record_offset); });
  for (const ChunkIndex& ci : whole.chunk_indexes) lengths[ci.chunk_start_offset] = ci.chunk_length;
  for (auto& e : chunk_end) e += lengths.at(e);
  ASSERT_EQ(chunk_end.size(), sent.size());
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    const std::string_view part(bytes.data(), cut);
    if (cut < 8) {
      EXPECT_THROW(read_bytes(part, "part", nullptr), Error) << cut;
      continue;
    }
    std::vector<std::string> got;
    ReadReport r;
    ASSERT_NO_THROW(
        r = read_bytes(part, "part", [&](const MessageView& m) { got.emplace_back(m.data); }))
        << cut;
    std::size_t expected = 0;
    while (expected < chunk_end.size() && chunk_end[expected] <= cut) ++expected;
    ASSERT_EQ(got.size(), expected) << "cut at " << cut;
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], sent[i].data) << cut;
    EXPECT_FALSE(r.complete) << cut;
    ASSERT_TRUE(r.cut.has_value()) << cut;
    EXPECT_EQ(r.cut->rfind("part: ", 0), 0U) << *r.cut;
    EXPECT_NE(r.cut->find("read " + std::to_string(expected) + " messages"), std::string::npos)
        << *r.cut;
    EXPECT_LE(r.read_bytes, cut);
  }
}

TEST(McapReader, AKilledWritersFileReadsUpToItsLastFlush) {
  const std::string path = fresh_file("killed");
  const std::string copy = fresh_file("killed_copy");
  {
    WriterOptions o;
    o.sync = false;
    Writer w(path, o);
    const auto s = w.add_schema("teleop::A", "omgidl", "module teleop { struct A { long x; }; };");
    const auto c = w.add_channel(s, "teleop/a", "cdr");
    for (int i = 0; i < 10; ++i) w.write(c, static_cast<std::uint32_t>(i), 100 + i, 100 + i, "x");
    w.flush();
    for (int i = 0; i < 5; ++i) w.write(c, 10, 200, 200, "lost");  // never flushed
    EXPECT_EQ(fs::file_size(path), w.bytes_written());
    // What a SIGKILL now would leave on disk: the file as it is, before close() completes it.
    fs::copy_file(path, copy);
  }
  const std::string path_read = copy;
  std::uint64_t n = 0;
  const ReadReport r = read(path_read, [&](const MessageView& m) {
    EXPECT_EQ(m.data, "x");
    ++n;
  });
  EXPECT_EQ(n, 10U);
  EXPECT_FALSE(r.complete);
  ASSERT_TRUE(r.cut.has_value());
  EXPECT_NE(r.cut->find("after a whole record, without the summary and footer"), std::string::npos)
      << *r.cut;
}

void expect_error(std::string_view bytes, const std::string& needle) {
  try {
    (void)read_bytes(bytes, "f.mcap", nullptr);
    ADD_FAILURE() << "no error, expected one with '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

std::string small_file() {
  const std::string path = fresh_file("small");
  write_file(path, 6, 1 << 20, 0);
  return slurp(path);
}

TEST(McapReader, RefusesDamageByOffsetWithoutCrashing) {
  const std::string good = small_file();
  expect_error("", "shorter than the MCAP magic");
  expect_error("PK\x03\x04 not mcap at all", "f.mcap: offset 0: bad magic");
  std::string s = good;
  s[8] = 0x05;  // a Message where the Header must be
  expect_error(s, "f.mcap: offset 8: Message (0x05): the first record must be a Header");
  s = good;
  s[8] = 0x00;
  expect_error(s, "opcode 0x00 is not a record");
  // A Header whose profile length runs past the record.
  s = good;
  s[8 + 9] = '\x7f';
  expect_error(s, "f.mcap: offset 8: Header (0x01): field profile runs past the end of its record");
  // One byte of the first chunk's records changed: its CRC names it.
  const ReadReport r = read_bytes(good, "g", nullptr);
  ASSERT_FALSE(r.chunk_indexes.empty());
  s = good;
  s[r.chunk_indexes[0].chunk_start_offset + 9 + 40 + 30] ^= 0x01;
  expect_error(s, "Chunk (0x06): chunk CRC mismatch");
  // Bytes after the closing magic.
  expect_error(good + "x", "1 bytes after the closing magic");
  // A message on a channel no record defines (the chunk's CRC disabled to reach it).
  s = good;
  const std::size_t chunk = r.chunk_indexes[0].chunk_start_offset;
  std::memset(s.data() + chunk + 9 + 24, 0, 4);  // uncompressed_crc = 0
  s[chunk + 9 + 40 + 9] = '\x33';                // the first message's channel_id
  expect_error(s, "a message on channel 51, which no Channel record before it defines");
}

TEST(McapReader, RefusesACompressedChunkNamingItsCompression) {
  const std::string good = small_file();
  const ReadReport r = read_bytes(good, "g", nullptr);
  ASSERT_FALSE(r.chunk_indexes.empty());
  // Rebuild the first chunk with compression "zstd": same bytes, a 4-byte longer string.
  const std::size_t at = r.chunk_indexes[0].chunk_start_offset;
  std::string chunk = good.substr(at, r.chunk_indexes[0].chunk_length);
  std::uint64_t len = 0;
  std::memcpy(&len, chunk.data() + 1, 8);
  len += 4;
  std::memcpy(chunk.data() + 1, &len, 8);
  const std::uint32_t four = 4;
  std::memcpy(chunk.data() + 9 + 28, &four, 4);
  chunk.insert(9 + 32, "zstd");
  const std::string s = good.substr(0, at) + chunk;
  expect_error(s, "compression 'zstd' is not read here");
}

TEST(McapReader, RandomGarbageAfterTheMagicNeverCrashes) {
  std::mt19937 rng(7);
  const std::string good = small_file();
  for (int round = 0; round < 2000; ++round) {
    std::string s = good;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < flips; ++k) s[8 + rng() % (s.size() - 8)] = static_cast<char>(rng());
    try {
      (void)read_bytes(s, "fuzzed", nullptr);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("fuzzed"), std::string::npos) << e.what();
    }
  }
}

TEST(McapWriter, RefusesAnExistingFileAndUnknownIds) {
  const std::string path = fresh_file("exists");
  { std::ofstream(path) << "x"; }
  EXPECT_THROW(Writer(path, {}), Error);
  fs::remove(path);
  Writer w(path, {"", "", 1024, false});
  EXPECT_THROW(w.add_channel(3, "t", "cdr"), Error);
  EXPECT_THROW(w.write(1, 0, 0, 0, "x"), Error);
  w.close();
  EXPECT_THROW(w.write(1, 0, 0, 0, "x"), Error);
  const ReadReport r = read(path, nullptr);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.messages, 0U);
}

TEST(McapReader, RefusesAFolderAndAMissingFile) {
  EXPECT_THROW(read(::testing::TempDir(), nullptr), Error);
  EXPECT_THROW(read(fresh_file("missing"), nullptr), Error);
  EXPECT_FALSE(has_magic(fresh_file("missing")));
}

TEST(McapCopy, ACutFileCopiesIntoAClosedIndexedFileWithItsWholeRecords) {
  const std::string path = fresh_file("to_cut");
  const auto sent = write_file(path, 40, 150, 7);
  const std::string bytes = slurp(path);
  const std::string cut = fresh_file("cut_copy_in");
  { std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 3); }
  std::vector<std::string> before;
  const ReadReport in = read(cut, [&](const MessageView& m) { before.emplace_back(m.data); });
  ASSERT_FALSE(in.complete);
  ASSERT_GT(before.size(), 5U);
  const std::string out = fresh_file("cut_copy_out");
  const ReadReport copied = copy(cut, out, {"", "", 1 << 20, false});
  EXPECT_EQ(copied.messages, before.size());
  std::vector<std::string> after;
  std::vector<std::string> topics;
  const ReadReport r = read(out, [&](const MessageView& m) {
    after.emplace_back(m.data);
    topics.push_back(m.channel->topic);
  });
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(after, before);
  for (std::size_t i = 0; i < after.size(); ++i) {
    EXPECT_EQ(topics[i], sent[i].channel == 1 ? "teleop/a" : "teleop/b") << i;
  }
  EXPECT_EQ(r.metadata.size(), in.metadata.size());
  EXPECT_EQ(r.library, "teleop-dds copy");
  // Not an MCAP file: refused, and no file is left behind.
  const std::string junk = fresh_file("junk");
  { std::ofstream(junk) << "not mcap"; }
  const std::string junk_out = fresh_file("junk_out");
  EXPECT_THROW(copy(junk, junk_out, {}), Error);
  EXPECT_FALSE(fs::exists(junk_out));
}

TEST(McapCrc32, MatchesTheStandardCheckValue) {
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926U);
  EXPECT_EQ(crc32("6789", 4, crc32("12345", 5)), 0xCBF43926U);
}

}  // namespace
}  // namespace teleop::mcap

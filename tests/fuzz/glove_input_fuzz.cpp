// Fuzzes the real glove inputs' pure part (teleop::gloves): the CyberGlove's frame splitter
// and record parser on arbitrary serial bytes, and the glove datagram's decoder on arbitrary
// UDP payloads, as teleop-glove meets them on the line and on the port.
//
// Input: byte 0 sets the size of the pieces the stream is fed in (1..64: a serial port cuts
// the stream anywhere) and, by its low bit, an 18- or 22-sensor glove; the rest is both the
// byte stream and one datagram.
//
// Invariants: the stream in pieces splits into the same frames as in one piece; no frame holds
// a NUL or is longer than kMaxFrame; a parsed record has exactly the glove's sensor count, no
// sensor 0, and maps onto a sample of its map's model (22 counts, or 18 for the 18-sensor
// glove) that the model's check accepts; a decoded datagram has the count its model says and values in the documented ranges, and encodes back
// to the same bytes.

#include <cmath>
#include <numbers>
#include <vector>

#include "fuzz_support.hpp"
#include "teleop/gloves/cyberglove.hpp"
#include "teleop/gloves/udp_glove.hpp"

namespace tg = teleop::gloves;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::size_t piece = 1 + data[0] % 64;
  const int sensors = (data[0] & 1) != 0 ? 18 : 22;
  const std::span<const std::uint8_t> stream(data + 1, size - 1);

  std::vector<std::vector<std::uint8_t>> whole, pieces;
  tg::FrameSplitter one, many;
  one.feed(stream, whole);
  for (std::size_t at = 0; at < stream.size(); at += piece) {
    many.feed(stream.subspan(at, std::min(piece, stream.size() - at)), pieces);
  }
  FUZZ_CHECK(whole == pieces);
  FUZZ_CHECK(one.overlong() == many.overlong());
  const tg::ChannelMap map = tg::default_channel_map(sensors);
  for (const std::vector<std::uint8_t>& f : whole) {
    FUZZ_CHECK(f.size() <= tg::kMaxFrame);
    for (const std::uint8_t b : f) FUZZ_CHECK(b != 0);
    const tg::RecordParse p = tg::parse_record(f, sensors, true);
    FUZZ_CHECK(p.record.has_value() == (p.problem == tg::FrameProblem::kNone));
    if (!p.record) continue;
    FUZZ_CHECK(p.record->sensors.size() == static_cast<std::size_t>(sensors));
    const std::vector<double> ch = tg::to_channels(*p.record, map);
    FUZZ_CHECK(ch.size() == (sensors == 18 ? 18u : 22u));
    FUZZ_CHECK(tg::check_glove_values(tg::channel_map_model(map), ch).empty());
  }

  const tg::DatagramDecode d = tg::decode_datagram(stream);
  FUZZ_CHECK(d.datagram.has_value() == d.problem.empty());
  if (d.datagram) {
    const bool raw = d.datagram->model != tg::DatagramModel::kJointAngles20;
    FUZZ_CHECK(d.datagram->values.size() ==
               (d.datagram->model == tg::DatagramModel::kCyberGloveRaw22   ? 22u
                : d.datagram->model == tg::DatagramModel::kCyberGloveRaw18 ? 18u
                                                                           : 20u));
    for (const double v : d.datagram->values) {
      FUZZ_CHECK(raw ? (v >= 1.0 && v <= 255.0)
                     : (std::isfinite(v) && std::abs(v) <= 2.0 * std::numbers::pi));
    }
    const std::vector<std::uint8_t> again = tg::encode_datagram(*d.datagram);
    FUZZ_CHECK(std::equal(again.begin(), again.end(), stream.begin(), stream.end()));
  }
  return 0;
}

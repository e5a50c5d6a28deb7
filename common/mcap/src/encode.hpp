#pragma once
// Little-endian encoding of MCAP's fields and records (shared by the writer's records).

#include <cstdint>
#include <string>
#include <string_view>

#include "teleop/mcap/mcap.hpp"

namespace teleop::mcap::detail {

inline void put_u8(std::string& out, std::uint8_t v) { out.push_back(static_cast<char>(v)); }
template <typename T>
void put_le(std::string& out, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFFU));
  }
}
inline void put_string(std::string& out, std::string_view s) {
  put_le<std::uint32_t>(out, static_cast<std::uint32_t>(s.size()));
  out.append(s);
}
inline void put_key_values(std::string& out, const KeyValues& kv) {
  std::string body;
  for (const auto& [k, v] : kv) {
    put_string(body, k);
    put_string(body, v);
  }
  put_le<std::uint32_t>(out, static_cast<std::uint32_t>(body.size()));
  out += body;
}
inline void put_u16_u64_map(std::string& out, const std::map<std::uint16_t, std::uint64_t>& m) {
  put_le<std::uint32_t>(out, static_cast<std::uint32_t>(m.size() * 10));
  for (const auto& [k, v] : m) {
    put_le<std::uint16_t>(out, k);
    put_le<std::uint64_t>(out, v);
  }
}
/// Appends the record `op` with `content`: opcode, uint64 length, content.
inline void put_record(std::string& out, Opcode op, std::string_view content) {
  put_u8(out, static_cast<std::uint8_t>(op));
  put_le<std::uint64_t>(out, content.size());
  out.append(content);
}

}  // namespace teleop::mcap::detail

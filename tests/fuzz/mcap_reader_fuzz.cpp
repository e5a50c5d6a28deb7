// Fuzzes the MCAP reader (teleop::mcap::read_bytes, read) and the MCAP session readers
// (teleop::session::inspect_mcap, load_glove_mcap: Fast DDS's deserialization of each
// message) on one arbitrary file.
//
// Invariants: only teleop::Error, naming the file, leaves a reader; every message handed to
// the callback lies within the bytes read and names a channel the file defined; the report's
// message count is the callback's; a complete file was read to its last byte and is not cut;
// the file read from disk gives the same report as its bytes in memory.

#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "teleop/core/error.hpp"
#include "teleop/mcap/mcap.hpp"
#include "teleop/session/mcap_session.hpp"

namespace {

struct Seen {
  std::uint64_t messages = 0;
  bool ok = false;
  bool complete = false;
  std::uint64_t read_bytes = 0;
};

Seen read_checked(std::string_view bytes, const std::string& name, bool from_disk) {
  Seen seen;
  try {
    const auto on_message = [&](const teleop::mcap::MessageView& m) {
      FUZZ_CHECK(m.channel != nullptr);
      FUZZ_CHECK(m.record_offset < bytes.size());
      FUZZ_CHECK(m.index == seen.messages + 1);
      if (!m.data.empty() && !from_disk) {
        FUZZ_CHECK(m.data.data() >= bytes.data());
        FUZZ_CHECK(m.data.data() + m.data.size() <= bytes.data() + bytes.size());
      }
      ++seen.messages;
    };
    const teleop::mcap::ReadReport r = from_disk
                                           ? teleop::mcap::read(name, on_message)
                                           : teleop::mcap::read_bytes(bytes, name, on_message);
    FUZZ_CHECK(r.messages == seen.messages);
    FUZZ_CHECK(r.read_bytes <= bytes.size());
    FUZZ_CHECK(r.file_bytes == bytes.size());
    if (r.complete) {
      FUZZ_CHECK(!r.cut.has_value());
      FUZZ_CHECK(r.read_bytes == bytes.size());
    } else {
      FUZZ_CHECK(r.cut.has_value());
    }
    seen.ok = true;
    seen.complete = r.complete;
    seen.read_bytes = r.read_bytes;
  } catch (const teleop::Error& e) {
    FUZZ_CHECK(std::string(e.what()).find(name) != std::string::npos);
  } catch (const std::exception& e) {
    teleop::fuzz::unexpected(e, "non-teleop exception");
  }
  return seen;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = teleop::fuzz::text_of(data, size);
  const std::string path = (teleop::fuzz::scratch_dir() / "session.mcap").string();
  teleop::fuzz::write_file(path, bytes);
  const Seen memory = read_checked(bytes, path, false);
  const Seen disk = read_checked(bytes, path, true);
  FUZZ_CHECK(memory.ok == disk.ok);
  FUZZ_CHECK(memory.messages == disk.messages || !memory.ok);
  FUZZ_CHECK(memory.complete == disk.complete);
  try {
    (void)teleop::session::inspect_mcap(path);
    (void)teleop::session::load_glove_mcap(path);
  } catch (const teleop::Error& e) {
    FUZZ_CHECK(std::string(e.what()).find(path) != std::string::npos);
  } catch (const std::exception& e) {
    teleop::fuzz::unexpected(e, "non-teleop exception");
  }
  return 0;
}

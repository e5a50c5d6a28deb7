#pragma once
// MCAP files, as the published MCAP specification defines them (magic, Header, a data section
// of records, DataEnd, a Summary section, Summary Offsets, Footer, magic; integers little
// endian; CRC-32 as zlib's).
//
// The writer puts messages in uncompressed chunks. A chunk is written whole, with its Message
// Index records, by one write(2) when it reaches `chunk_size` bytes and at every flush();
// Schema, Channel and Metadata records are written before the chunk that first needs them.
// A writer killed at any moment therefore leaves a file that ends at a record boundary up to
// its last write (or inside the one record being written), which the reader reads up to its
// last whole record. close() adds DataEnd, the Summary section (Schema, Channel, Statistics,
// Metadata Index and Chunk Index records), the Summary Offsets and the Footer, so that a
// cleanly closed file is indexed and seekable.
//
// Memory: the writer keeps one open chunk (at most about chunk_size bytes plus one message) and
// one Chunk Index entry per written chunk (about 100 bytes); the reader keeps one record.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace teleop::mcap {

inline constexpr std::array<unsigned char, 8> kMagic{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// CRC-32 (ISO-HDLC, zlib's crc32): `crc32(b, n, crc32(a, m))` is the CRC of a then b.
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t previous = 0);

using KeyValues = std::vector<std::pair<std::string, std::string>>;

struct Schema {
  std::uint16_t id = 0;
  std::string name;      // e.g. "teleop::GloveSample"
  std::string encoding;  // e.g. "omgidl"
  std::string data;      // the schema text
  bool operator==(const Schema&) const = default;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // e.g. "cdr"
  KeyValues metadata;
  bool operator==(const Channel&) const = default;
};

struct Metadata {
  std::string name;
  KeyValues values;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;  // ns
  std::uint64_t message_end_time = 0;    // ns
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct ChunkIndex {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;  // from the start of the file
  std::uint64_t chunk_length = 0;        // the whole Chunk record
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

struct WriterOptions {
  std::string library;               // the Header's library field
  std::string profile;               // the Header's profile field ("" or e.g. "ros2")
  std::size_t chunk_size = 1 << 20;  // bytes of records after which a chunk is written
  bool sync = true;                  // fdatasync after every flush() and close()
};

/// Writes one MCAP file. Not thread-safe: one caller at a time.
class Writer {
 public:
  /// Creates `path` (which must not exist) and writes the magic and the Header.
  /// @throws teleop::Error naming the path.
  Writer(std::string path, WriterOptions options);
  /// close() if it was not called; an error is logged, not thrown.
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// @returns the new schema's id (from 1). @throws teleop::Error when closed.
  std::uint16_t add_schema(std::string name, std::string encoding, std::string data);
  /// @returns the new channel's id (from 1). @throws teleop::Error for an unknown schema id.
  std::uint16_t add_channel(std::uint16_t schema_id, std::string topic,
                            std::string message_encoding, KeyValues metadata = {});
  void add_metadata(std::string name, KeyValues values);
  /// Appends one message to the open chunk; log_time and publish_time in ns. A chunk that
  /// reaches chunk_size is written (without a sync).
  /// @throws teleop::Error for an unknown channel id or a write error.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
             std::uint64_t publish_time, std::string_view data);
  /// write_pending(), then sync(). @throws teleop::Error.
  void flush();
  /// Writes the open chunk and every pending record (one write(2)), without a sync.
  void write_pending();
  /// fdatasync (when options.sync). Safe while another thread calls the others: it only syncs
  /// the file. @throws teleop::Error.
  void sync();
  /// flush(), then DataEnd, the Summary section, Summary Offsets, Footer and magic; the file
  /// is closed. Idempotent. @throws teleop::Error on a write error. After a write error
  /// (thrown once, by whichever call met it) the file stays as the disk has it: close() and
  /// the destructor write nothing more and report nothing again.
  void close();

  const std::string& path() const { return path_; }
  std::uint64_t message_count() const { return statistics_.message_count; }
  /// Bytes handed to the file so far.
  std::uint64_t bytes_written() const { return offset_; }

 private:
  void close_chunk();
  void write_out(std::string& bytes);

  std::string path_;
  WriterOptions options_;
  std::atomic<int> fd_{-1};
  bool closed_ = false;
  bool write_failed_ = false;  // a write error was thrown: nothing more is written
  std::uint64_t offset_ = 0;    // bytes written to the file
  std::uint32_t data_crc_ = 0;  // CRC of every byte written, up to DataEnd
  std::string pending_;         // whole records, written at the next write_out
  // The open chunk.
  std::string chunk_records_;
  std::uint64_t chunk_start_time_ = 0;
  std::uint64_t chunk_end_time_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  // For the summary.
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> metadata_offsets_;  // offset, length
  std::vector<std::string> metadata_names_;
  std::vector<ChunkIndex> chunks_;
  Statistics statistics_;
};

/// One message as read, valid during the callback only.
struct MessageView {
  const Channel* channel = nullptr;
  const Schema* schema = nullptr;  // nullptr when the channel has no schema
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      // ns
  std::uint64_t publish_time = 0;  // ns
  std::string_view data;
  std::uint64_t record_offset = 0;  // the file offset of its Chunk record (or its own record)
  std::uint64_t index = 0;          // from 1, in file order
};

/// What a read found.
struct ReadReport {
  std::string profile;
  std::string library;
  /// A cleanly closed file: DataEnd, the Summary section and the Footer read and checked (the
  /// Statistics' counts and each Chunk Index against the chunks read).
  bool complete = false;
  std::uint64_t messages = 0;
  std::uint64_t chunks = 0;
  std::uint64_t file_bytes = 0;
  std::uint64_t read_bytes = 0;  // bytes read as whole records: up to the cut in a cut file
  /// For a file cut short: "PATH: ..." saying where it ends and what was dropped.
  std::optional<std::string> cut;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<Metadata> metadata;
  std::optional<Statistics> statistics;   // from the summary
  std::vector<ChunkIndex> chunk_indexes;  // from the summary
};

using MessageCallback = std::function<void(const MessageView&)>;

/// Reads the MCAP file `path` in file order, calling `on_message` for every message of every
/// whole record. A file cut short (a killed writer, a copy cut short) is read up to its last
/// whole record and the cut is reported in ReadReport::cut.
/// @throws teleop::Error "PATH: offset N: what" on what no writer writes: bad magic, an
/// invalid opcode, a field past its record's end, a CRC mismatch, a compressed chunk (this
/// reader reads uncompressed ones), a message on an unknown channel, a summary that disagrees
/// with the data, bytes after the closing magic, a record over 1 GiB; and on a read error.
ReadReport read(const std::string& path, const MessageCallback& on_message);
/// The same on bytes in memory; `name` stands for the path in messages.
ReadReport read_bytes(std::string_view bytes, const std::string& name,
                      const MessageCallback& on_message);

/// Copies every schema, channel, metadata record and message of the MCAP file `in` (one cut
/// short too: its whole records) into a new, closed and indexed file `out` (which must not
/// exist), in file order (ids renumbered from 1 in order of first use; the metadata after the
/// messages). @returns the report of reading `in`.
/// @throws teleop::Error as read() and Writer do; `out` is then removed.
ReadReport copy(const std::string& in, const std::string& out, WriterOptions options);

/// True when the file at `path` starts with the MCAP magic.
bool has_magic(const std::string& path);

}  // namespace teleop::mcap

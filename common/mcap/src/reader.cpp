#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <set>

#include "teleop/core/error.hpp"
#include "teleop/mcap/mcap.hpp"

namespace teleop::mcap {
namespace {

constexpr std::uint64_t kRecordPrefix = 9;  // opcode, uint64 length
/// The largest record read (a chunk is read whole): the project's chunks are about 1 MiB.
constexpr std::uint64_t kMaxRecord = std::uint64_t{1} << 30;

const char* opcode_name(std::uint8_t op) {
  switch (static_cast<Opcode>(op)) {
    case Opcode::kHeader:
      return "Header";
    case Opcode::kFooter:
      return "Footer";
    case Opcode::kSchema:
      return "Schema";
    case Opcode::kChannel:
      return "Channel";
    case Opcode::kMessage:
      return "Message";
    case Opcode::kChunk:
      return "Chunk";
    case Opcode::kMessageIndex:
      return "Message Index";
    case Opcode::kChunkIndex:
      return "Chunk Index";
    case Opcode::kAttachment:
      return "Attachment";
    case Opcode::kAttachmentIndex:
      return "Attachment Index";
    case Opcode::kStatistics:
      return "Statistics";
    case Opcode::kMetadata:
      return "Metadata";
    case Opcode::kMetadataIndex:
      return "Metadata Index";
    case Opcode::kSummaryOffset:
      return "Summary Offset";
    case Opcode::kDataEnd:
      return "Data End";
  }
  return op >= 0x80 ? "private" : "unknown";
}

std::string opcode_text(std::uint8_t op) {
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", op);
  return std::string(opcode_name(op)) + " (" + hex + ")";
}

/// The bytes of a file, read at offsets: pread on a file, or memory.
class Input {
 public:
  explicit Input(std::string_view bytes) : bytes_(bytes), size_(bytes.size()) {}
  explicit Input(int fd, std::uint64_t size) : fd_(fd), size_(size) {}
  std::uint64_t size() const { return size_; }
  /// Reads [offset, offset + n), within the size. @throws Error on a read error.
  std::string_view at(std::uint64_t offset, std::uint64_t n, std::string& buffer,
                      const std::string& name) const {
    if (fd_ < 0)
      return bytes_.substr(static_cast<std::size_t>(offset), static_cast<std::size_t>(n));
    buffer.resize(static_cast<std::size_t>(n));
    std::uint64_t done = 0;
    while (done < n) {
      const ssize_t r = ::pread(fd_, buffer.data() + done, static_cast<std::size_t>(n - done),
                                static_cast<off_t>(offset + done));
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) {
        throw Error(name + ": read failed at offset " + std::to_string(offset + done) + ": " +
                    (r < 0 ? std::strerror(errno) : "the file became shorter"));
      }
      done += static_cast<std::uint64_t>(r);
    }
    return buffer;
  }

 private:
  std::string_view bytes_;
  int fd_ = -1;
  std::uint64_t size_;
};

/// Bounds-checked little-endian fields of one record's content.
class Fields {
 public:
  Fields(std::string_view content, std::string where)
      : content_(content), where_(std::move(where)) {}
  template <typename T>
  T le(const char* field) {
    need(sizeof(T), field);
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(content_[pos_ + i])) << (8 * i);
    }
    pos_ += sizeof(T);
    return static_cast<T>(v);
  }
  std::string_view bytes(std::uint64_t n, const char* field) {
    need(n, field);
    const std::string_view s = content_.substr(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  std::string string(const char* field) {
    const auto n = le<std::uint32_t>(field);
    return std::string(bytes(n, field));
  }
  KeyValues key_values(const char* field) {
    const auto n = le<std::uint32_t>(field);
    Fields m(bytes(n, field), where_);
    KeyValues kv;
    while (!m.done()) {
      std::string k = m.string(field);
      std::string v = m.string(field);
      kv.emplace_back(std::move(k), std::move(v));
    }
    return kv;
  }
  std::map<std::uint16_t, std::uint64_t> u16_u64_map(const char* field) {
    const auto n = le<std::uint32_t>(field);
    Fields m(bytes(n, field), where_);
    std::map<std::uint16_t, std::uint64_t> out;
    while (!m.done()) {
      const auto k = m.le<std::uint16_t>(field);
      out[k] = m.le<std::uint64_t>(field);
    }
    return out;
  }
  std::string_view rest() {
    const std::string_view s = content_.substr(pos_);
    pos_ = content_.size();
    return s;
  }
  bool done() const { return pos_ == content_.size(); }
  [[noreturn]] void fail(const std::string& what) const { throw Error(where_ + ": " + what); }

 private:
  void need(std::uint64_t n, const char* field) const {
    if (n > content_.size() - pos_) {
      fail(std::string("field ") + field + " runs past the end of its record (" +
           std::to_string(content_.size()) + " bytes)");
    }
  }
  std::string_view content_;
  std::size_t pos_ = 0;
  std::string where_;
};

class Parser {
 public:
  Parser(const Input& in, std::string name, const MessageCallback& cb)
      : in_(in), name_(std::move(name)), cb_(cb) {}

  ReadReport run() {
    report_.file_bytes = in_.size();
    if (in_.size() < kMagic.size()) {
      throw Error(name_ + ": " + std::to_string(in_.size()) +
                  " bytes, shorter than the MCAP magic: not an MCAP file (or cut before "
                  "anything was written)");
    }
    std::string buffer;
    const std::string_view magic = in_.at(0, kMagic.size(), buffer, name_);
    if (std::memcmp(magic.data(), kMagic.data(), kMagic.size()) != 0) {
      throw Error(name_ + ": offset 0: bad magic, not an MCAP file");
    }
    crc_ = crc32(magic.data(), magic.size());
    std::uint64_t off = kMagic.size();
    bool first = true;
    while (true) {
      const std::uint64_t left = in_.size() - off;
      if (footer_) {
        check_end(off);
        break;
      }
      if (left == 0) {
        cut(off, "the file ends after the record before it");
        break;
      }
      if (left < kRecordPrefix) {
        cut(off, "the file ends inside a record's opcode and length");
        break;
      }
      const std::string_view prefix = in_.at(off, kRecordPrefix, buffer, name_);
      const auto op = static_cast<std::uint8_t>(prefix[0]);
      std::uint64_t len = 0;
      for (int i = 0; i < 8; ++i) {
        len |= static_cast<std::uint64_t>(static_cast<unsigned char>(prefix[1 + i])) << (8 * i);
      }
      const std::string where = name_ + ": offset " + std::to_string(off) + ": " + opcode_text(op);
      if (op == 0)
        throw Error(name_ + ": offset " + std::to_string(off) + ": opcode 0x00 is not a record");
      if (first && static_cast<Opcode>(op) != Opcode::kHeader) {
        throw Error(where + ": the first record must be a Header");
      }
      if (len > left - kRecordPrefix) {
        cut(off, "the " + std::string(opcode_name(op)) + " record there holds " +
                     std::to_string(len) + " bytes, the file has " +
                     std::to_string(left - kRecordPrefix) + " after its length");
        break;
      }
      if (len > kMaxRecord) {
        throw Error(where + ": a record of " + std::to_string(len) +
                    " bytes, more than this reader takes (" + std::to_string(kMaxRecord) + ")");
      }
      const std::uint32_t crc_before = crc_;
      crc_ = crc32(prefix.data(), prefix.size(), crc_);
      std::string content_buffer;
      const std::string_view content = in_.at(off + kRecordPrefix, len, content_buffer, name_);
      if (static_cast<Opcode>(op) == Opcode::kDataEnd) {
        data_end(Fields(content, where), crc_before);
      } else if (static_cast<Opcode>(op) == Opcode::kFooter) {
        footer_at_ = off;
        footer(Fields(content, where));
      } else {
        record(op, content, off, where);
      }
      crc_ = crc32(content.data(), content.size(), crc_);
      first = false;
      off += kRecordPrefix + len;
      report_.read_bytes = off;
      if (footer_ && in_.size() - off < kMagic.size()) {
        cut(off, "the file ends inside the closing magic");
        break;
      }
    }
    return std::move(report_);
  }

 private:
  void cut(std::uint64_t off, const std::string& why) {
    report_.read_bytes = off;
    if (after_data_end_) {
      report_.cut = name_ + ": cut at offset " + std::to_string(off) + " of " +
                    std::to_string(in_.size()) + " bytes, in its summary section (" + why +
                    "; a writer stopped while closing): read " + std::to_string(report_.messages) +
                    " messages, every one the file holds, but not its index";
      return;
    }
    if (off == in_.size()) {
      report_.cut = name_ + ": ends at offset " + std::to_string(off) +
                    " after a whole record, without the summary and footer of a closed file (a "
                    "writer killed, or a copy cut short): read " +
                    std::to_string(report_.messages) + " messages";
      return;
    }
    report_.cut = name_ + ": cut at offset " + std::to_string(off) + " of " +
                  std::to_string(in_.size()) + " bytes (" + why +
                  "; a writer killed, or a copy "
                  "cut short): read " +
                  std::to_string(report_.messages) +
                  " messages in whole "
                  "records, dropped the last " +
                  std::to_string(in_.size() - off) + " bytes";
  }

  void check_end(std::uint64_t off) {
    std::string buffer;
    const std::string_view magic = in_.at(off, kMagic.size(), buffer, name_);
    if (std::memcmp(magic.data(), kMagic.data(), kMagic.size()) != 0) {
      throw Error(name_ + ": offset " + std::to_string(off) +
                  ": bad closing magic after the Footer");
    }
    if (in_.size() != off + kMagic.size()) {
      throw Error(name_ + ": offset " + std::to_string(off + kMagic.size()) + ": " +
                  std::to_string(in_.size() - off - kMagic.size()) +
                  " bytes after the closing magic");
    }
    report_.read_bytes = in_.size();
    check_summary();
  }

  void data_end(Fields f, std::uint32_t crc_before) {
    if (after_data_end_) f.fail("a second Data End");
    const auto crc = f.le<std::uint32_t>("data_section_crc");
    if (crc != 0 && crc != crc_before) {
      f.fail("data section CRC mismatch (the file was changed after it was written)");
    }
    after_data_end_ = true;
  }

  void footer(Fields f) {
    summary_start_ = f.le<std::uint64_t>("summary_start");
    summary_offset_start_ = f.le<std::uint64_t>("summary_offset_start");
    const auto crc = f.le<std::uint32_t>("summary_crc");
    if (summary_start_ != 0 && crc != 0) {
      if (summary_start_ > footer_at_) f.fail("summary_start past the Footer");
      // The CRC covers the summary through the Footer's summary_offset_start field.
      std::string buffer;
      const std::uint64_t n = footer_at_ + kRecordPrefix + 16 - summary_start_;
      const std::string_view bytes = in_.at(summary_start_, n, buffer, name_);
      if (crc32(bytes.data(), bytes.size()) != crc) f.fail("summary CRC mismatch");
    }
    footer_ = true;
  }

  void check_summary() {
    const std::string where = name_ + ": summary";
    if (!after_data_end_) throw Error(where + ": a Footer without a Data End before it");
    if (report_.statistics) {
      const Statistics& s = *report_.statistics;
      if (s.message_count != report_.messages) {
        throw Error(where + ": Statistics count " + std::to_string(s.message_count) +
                    " messages, the file holds " + std::to_string(report_.messages));
      }
      if (s.chunk_count != report_.chunks) {
        throw Error(where + ": Statistics count " + std::to_string(s.chunk_count) +
                    " chunks, the file holds " + std::to_string(report_.chunks));
      }
      for (const auto& [channel, n] : s.channel_message_counts) {
        const auto it = per_channel_.find(channel);
        if ((it == per_channel_.end() ? 0 : it->second) != n) {
          throw Error(where + ": Statistics count " + std::to_string(n) + " messages on channel " +
                      std::to_string(channel) + ", the file holds " +
                      std::to_string(it == per_channel_.end() ? 0 : it->second));
        }
      }
    }
    if (!report_.chunk_indexes.empty() && report_.chunk_indexes.size() != chunk_offsets_.size()) {
      throw Error(where + ": " + std::to_string(report_.chunk_indexes.size()) +
                  " Chunk Index records for " + std::to_string(chunk_offsets_.size()) + " chunks");
    }
    for (const ChunkIndex& ci : report_.chunk_indexes) {
      const auto it = chunk_offsets_.find(ci.chunk_start_offset);
      if (it == chunk_offsets_.end() || it->second != ci.chunk_length) {
        throw Error(where + ": a Chunk Index points at offset " +
                    std::to_string(ci.chunk_start_offset) + ", where no chunk of " +
                    std::to_string(ci.chunk_length) + " bytes starts");
      }
      for (const auto& [channel, offset] : ci.message_index_offsets) {
        if (index_offsets_.count({offset, channel}) == 0) {
          throw Error(where + ": a Chunk Index points at offset " + std::to_string(offset) +
                      ", where no Message Index of channel " + std::to_string(channel) + " starts");
        }
      }
    }
    report_.complete = true;
  }

  void record(std::uint8_t op, std::string_view content, std::uint64_t off,
              const std::string& where) {
    Fields f(content, where);
    switch (static_cast<Opcode>(op)) {
      case Opcode::kHeader:
        if (off != kMagic.size()) f.fail("a second Header");
        report_.profile = f.string("profile");
        report_.library = f.string("library");
        return;
      case Opcode::kSchema:
        schema(f);
        return;
      case Opcode::kChannel:
        channel(f);
        return;
      case Opcode::kMessage:
        if (after_data_end_) f.fail("a Message after the Data End");
        message(f, off);
        return;
      case Opcode::kChunk:
        if (after_data_end_) f.fail("a Chunk after the Data End");
        chunk(f, off, content.size());
        return;
      case Opcode::kMessageIndex: {
        const auto channel = f.le<std::uint16_t>("channel_id");
        const auto n = f.le<std::uint32_t>("records");
        (void)f.bytes(n, "records");
        if (n % 16 != 0) f.fail("records is not a whole number of (log_time, offset) pairs");
        index_offsets_.insert({off, channel});
        return;
      }
      case Opcode::kMetadata: {
        Metadata m;
        m.name = f.string("name");
        m.values = f.key_values("metadata");
        report_.metadata.push_back(std::move(m));
        return;
      }
      case Opcode::kStatistics: {
        if (!after_data_end_) f.fail("Statistics in the data section");
        Statistics s;
        s.message_count = f.le<std::uint64_t>("message_count");
        s.schema_count = f.le<std::uint16_t>("schema_count");
        s.channel_count = f.le<std::uint32_t>("channel_count");
        s.attachment_count = f.le<std::uint32_t>("attachment_count");
        s.metadata_count = f.le<std::uint32_t>("metadata_count");
        s.chunk_count = f.le<std::uint32_t>("chunk_count");
        s.message_start_time = f.le<std::uint64_t>("message_start_time");
        s.message_end_time = f.le<std::uint64_t>("message_end_time");
        s.channel_message_counts = f.u16_u64_map("channel_message_counts");
        report_.statistics = std::move(s);
        return;
      }
      case Opcode::kChunkIndex: {
        if (!after_data_end_) f.fail("a Chunk Index in the data section");
        ChunkIndex ci;
        ci.message_start_time = f.le<std::uint64_t>("message_start_time");
        ci.message_end_time = f.le<std::uint64_t>("message_end_time");
        ci.chunk_start_offset = f.le<std::uint64_t>("chunk_start_offset");
        ci.chunk_length = f.le<std::uint64_t>("chunk_length");
        ci.message_index_offsets = f.u16_u64_map("message_index_offsets");
        ci.message_index_length = f.le<std::uint64_t>("message_index_length");
        ci.compression = f.string("compression");
        ci.compressed_size = f.le<std::uint64_t>("compressed_size");
        ci.uncompressed_size = f.le<std::uint64_t>("uncompressed_size");
        report_.chunk_indexes.push_back(std::move(ci));
        return;
      }
      default:
        return;  // attachments, indexes of attachments and metadata, summary offsets, private
    }
  }

  void schema(Fields& f) {
    Schema s;
    s.id = f.le<std::uint16_t>("id");
    s.name = f.string("name");
    s.encoding = f.string("encoding");
    const auto n = f.le<std::uint32_t>("data");
    s.data = std::string(f.bytes(n, "data"));
    if (s.id == 0) return;  // invalid, ignored as the format says
    const auto [it, added] = report_.schemas.emplace(s.id, s);
    if (!added && !(it->second == s)) {
      f.fail("schema " + std::to_string(s.id) + " differs from the one before with its id");
    }
  }

  void channel(Fields& f) {
    Channel c;
    c.id = f.le<std::uint16_t>("id");
    c.schema_id = f.le<std::uint16_t>("schema_id");
    c.topic = f.string("topic");
    c.message_encoding = f.string("message_encoding");
    c.metadata = f.key_values("metadata");
    if (c.schema_id != 0 && report_.schemas.count(c.schema_id) == 0) {
      f.fail("channel " + std::to_string(c.id) + " names schema " + std::to_string(c.schema_id) +
             ", which no Schema record before it defines");
    }
    const auto [it, added] = report_.channels.emplace(c.id, c);
    if (!added && !(it->second == c)) {
      f.fail("channel " + std::to_string(c.id) + " differs from the one before with its id");
    }
  }

  void message(Fields& f, std::uint64_t record_offset) {
    MessageView m;
    const auto channel = f.le<std::uint16_t>("channel_id");
    m.sequence = f.le<std::uint32_t>("sequence");
    m.log_time = f.le<std::uint64_t>("log_time");
    m.publish_time = f.le<std::uint64_t>("publish_time");
    m.data = f.rest();
    const auto it = report_.channels.find(channel);
    if (it == report_.channels.end()) {
      f.fail("a message on channel " + std::to_string(channel) +
             ", which no Channel record before it defines");
    }
    m.channel = &it->second;
    const auto s = report_.schemas.find(it->second.schema_id);
    m.schema = s == report_.schemas.end() ? nullptr : &s->second;
    m.record_offset = record_offset;
    m.index = ++report_.messages;
    ++per_channel_[channel];
    if (cb_) cb_(m);
  }

  void chunk(Fields& f, std::uint64_t off, std::uint64_t content_size) {
    (void)f.le<std::uint64_t>("message_start_time");
    (void)f.le<std::uint64_t>("message_end_time");
    const auto uncompressed_size = f.le<std::uint64_t>("uncompressed_size");
    const auto crc = f.le<std::uint32_t>("uncompressed_crc");
    const std::string compression = f.string("compression");
    const auto n = f.le<std::uint64_t>("records");
    const std::string_view records = f.bytes(n, "records");
    if (!compression.empty()) {
      f.fail("compression '" + compression +
             "' is not read here (this reader reads uncompressed chunks, as the project "
             "writes them)");
    }
    if (uncompressed_size != records.size()) {
      f.fail("uncompressed_size " + std::to_string(uncompressed_size) + " but " +
             std::to_string(records.size()) + " bytes of records");
    }
    if (crc != 0 && crc32(records.data(), records.size()) != crc) {
      f.fail("chunk CRC mismatch (the chunk was changed after it was written)");
    }
    std::uint64_t pos = 0;
    while (pos < records.size()) {
      const std::string where = f_where(off, pos);
      if (records.size() - pos < kRecordPrefix) {
        throw Error(where + ": a record's opcode and length run past the chunk's end");
      }
      const auto op = static_cast<std::uint8_t>(records[pos]);
      std::uint64_t len = 0;
      for (int i = 0; i < 8; ++i) {
        len |= static_cast<std::uint64_t>(static_cast<unsigned char>(records[pos + 1 + i]))
               << (8 * i);
      }
      if (len > records.size() - pos - kRecordPrefix) {
        throw Error(where + ": " + opcode_text(op) + " runs past the chunk's end");
      }
      Fields inner(records.substr(pos + kRecordPrefix, len), where + ": " + opcode_text(op));
      switch (static_cast<Opcode>(op)) {
        case Opcode::kSchema:
          schema(inner);
          break;
        case Opcode::kChannel:
          channel(inner);
          break;
        case Opcode::kMessage:
          message(inner, off);
          break;
        default:
          if (op == 0) throw Error(where + ": opcode 0x00 is not a record");
          if (op < 0x80) {
            throw Error(where + ": " + opcode_text(op) + " record inside a chunk");
          }
          break;  // private records are skipped
      }
      pos += kRecordPrefix + len;
    }
    ++report_.chunks;
    chunk_offsets_[off] = kRecordPrefix + content_size;
  }

  std::string f_where(std::uint64_t chunk_off, std::uint64_t pos) const {
    return name_ + ": offset " + std::to_string(chunk_off) + ": Chunk, record at " +
           std::to_string(pos) + " of its records";
  }

  const Input& in_;
  std::string name_;
  const MessageCallback& cb_;
  ReadReport report_;
  std::uint32_t crc_ = 0;  // of every byte before the current record
  bool after_data_end_ = false;
  bool footer_ = false;
  std::uint64_t footer_at_ = 0;
  std::uint64_t summary_start_ = 0;
  std::uint64_t summary_offset_start_ = 0;
  std::map<std::uint16_t, std::uint64_t> per_channel_;
  std::map<std::uint64_t, std::uint64_t> chunk_offsets_;             // offset -> record length
  std::set<std::pair<std::uint64_t, std::uint16_t>> index_offsets_;  // Message Index records
};

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

ReadReport read_bytes(std::string_view bytes, const std::string& name,
                      const MessageCallback& on_message) {
  const Input in(bytes);
  return Parser(in, name, on_message).run();
}

ReadReport read(const std::string& path, const MessageCallback& on_message) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw Error(path + ": cannot open: " + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) {
    throw Error(path +
                ": not a regular file (a folder, device, FIFO or socket), expected an MCAP file");
  }
  Fd f;
  f.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (f.fd < 0) throw Error(path + ": cannot open: " + std::strerror(errno));
  if (::fstat(f.fd, &st) != 0) throw Error(path + ": cannot stat: " + std::strerror(errno));
  const Input in(f.fd, static_cast<std::uint64_t>(st.st_size));
  return Parser(in, path, on_message).run();
}

bool has_magic(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  Fd f;
  f.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (f.fd < 0) return false;
  unsigned char head[8];
  return ::pread(f.fd, head, sizeof head, 0) == static_cast<ssize_t>(sizeof head) &&
         std::memcmp(head, kMagic.data(), sizeof head) == 0;
}

}  // namespace teleop::mcap

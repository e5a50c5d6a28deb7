#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>

#include "encode.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/log.hpp"
#include "teleop/mcap/mcap.hpp"

namespace teleop::mcap {

using detail::put_key_values;
using detail::put_le;
using detail::put_record;
using detail::put_string;
using detail::put_u16_u64_map;

namespace {

std::string schema_record(const Schema& s) {
  std::string c;
  put_le<std::uint16_t>(c, s.id);
  put_string(c, s.name);
  put_string(c, s.encoding);
  put_string(c, s.data);
  std::string r;
  put_record(r, Opcode::kSchema, c);
  return r;
}

std::string channel_record(const Channel& ch) {
  std::string c;
  put_le<std::uint16_t>(c, ch.id);
  put_le<std::uint16_t>(c, ch.schema_id);
  put_string(c, ch.topic);
  put_string(c, ch.message_encoding);
  put_key_values(c, ch.metadata);
  std::string r;
  put_record(r, Opcode::kChannel, c);
  return r;
}

}  // namespace

Writer::Writer(std::string path, WriterOptions options)
    : path_(std::move(path)), options_(std::move(options)) {
  if (options_.chunk_size == 0) options_.chunk_size = 1;
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw Error(path_ + ": cannot create the MCAP file: " + std::strerror(errno) +
                (errno == EEXIST ? " (choose a new file name)" : ""));
  }
  pending_.assign(reinterpret_cast<const char*>(kMagic.data()), kMagic.size());
  std::string header;
  put_string(header, options_.profile);
  put_string(header, options_.library);
  put_record(pending_, Opcode::kHeader, header);
  try {
    write_out(pending_);
    sync();
  } catch (...) {
    ::close(fd_.exchange(-1));
    throw;
  }
}

Writer::~Writer() {
  try {
    close();
  } catch (const std::exception& e) {
    log::error(e.what());
  }
  if (fd_ >= 0) ::close(fd_);
}

std::uint16_t Writer::add_schema(std::string name, std::string encoding, std::string data) {
  if (closed_) throw Error(path_ + ": add_schema after close");
  if (schemas_.size() >= 0xFFFE) throw Error(path_ + ": too many schemas");
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), std::move(name), std::move(encoding),
           std::move(data)};
  pending_ += schema_record(s);
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string topic,
                                  std::string message_encoding, KeyValues metadata) {
  if (closed_) throw Error(path_ + ": add_channel after close");
  if (schema_id > schemas_.size()) {
    throw Error(path_ + ": add_channel: no schema " + std::to_string(schema_id));
  }
  if (channels_.size() >= 0xFFFE) throw Error(path_ + ": too many channels");
  Channel ch{static_cast<std::uint16_t>(channels_.size() + 1), schema_id, std::move(topic),
             std::move(message_encoding), std::move(metadata)};
  pending_ += channel_record(ch);
  channels_.push_back(std::move(ch));
  return channels_.back().id;
}

void Writer::add_metadata(std::string name, KeyValues values) {
  if (closed_) throw Error(path_ + ": add_metadata after close");
  std::string c;
  put_string(c, name);
  put_key_values(c, values);
  const std::uint64_t at = offset_ + pending_.size();
  put_record(pending_, Opcode::kMetadata, c);
  metadata_offsets_.emplace_back(at, offset_ + pending_.size() - at);
  metadata_names_.push_back(std::move(name));
  ++statistics_.metadata_count;
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                   std::uint64_t publish_time, std::string_view data) {
  if (closed_) throw Error(path_ + ": write after close");
  if (channel_id == 0 || channel_id > channels_.size()) {
    throw Error(path_ + ": write: no channel " + std::to_string(channel_id));
  }
  if (chunk_index_.empty()) {
    chunk_start_time_ = log_time;
    chunk_end_time_ = log_time;
  }
  chunk_start_time_ = std::min(chunk_start_time_, log_time);
  chunk_end_time_ = std::max(chunk_end_time_, log_time);
  chunk_index_[channel_id].emplace_back(log_time, chunk_records_.size());
  detail::put_u8(chunk_records_, static_cast<std::uint8_t>(Opcode::kMessage));
  put_le<std::uint64_t>(chunk_records_, 2 + 4 + 8 + 8 + data.size());
  put_le<std::uint16_t>(chunk_records_, channel_id);
  put_le<std::uint32_t>(chunk_records_, sequence);
  put_le<std::uint64_t>(chunk_records_, log_time);
  put_le<std::uint64_t>(chunk_records_, publish_time);
  chunk_records_.append(data);

  if (statistics_.message_count == 0) {
    statistics_.message_start_time = log_time;
    statistics_.message_end_time = log_time;
  }
  statistics_.message_start_time = std::min(statistics_.message_start_time, log_time);
  statistics_.message_end_time = std::max(statistics_.message_end_time, log_time);
  ++statistics_.message_count;
  ++statistics_.channel_message_counts[channel_id];

  if (chunk_records_.size() >= options_.chunk_size) {
    close_chunk();
    write_out(pending_);
  }
}

void Writer::close_chunk() {
  if (chunk_index_.empty()) return;
  ChunkIndex ci;
  ci.message_start_time = chunk_start_time_;
  ci.message_end_time = chunk_end_time_;
  ci.chunk_start_offset = offset_ + pending_.size();
  ci.compression = "";
  ci.compressed_size = chunk_records_.size();
  ci.uncompressed_size = chunk_records_.size();
  std::string head;
  put_le<std::uint64_t>(head, chunk_start_time_);
  put_le<std::uint64_t>(head, chunk_end_time_);
  put_le<std::uint64_t>(head, chunk_records_.size());
  put_le<std::uint32_t>(head, crc32(chunk_records_.data(), chunk_records_.size()));
  put_string(head, "");
  put_le<std::uint64_t>(head, chunk_records_.size());
  detail::put_u8(pending_, static_cast<std::uint8_t>(Opcode::kChunk));
  put_le<std::uint64_t>(pending_, head.size() + chunk_records_.size());
  pending_ += head;
  pending_ += chunk_records_;
  ci.chunk_length = offset_ + pending_.size() - ci.chunk_start_offset;
  const std::uint64_t index_start = offset_ + pending_.size();
  for (const auto& [channel, entries] : chunk_index_) {
    ci.message_index_offsets[channel] = offset_ + pending_.size();
    std::string c;
    put_le<std::uint16_t>(c, channel);
    put_le<std::uint32_t>(c, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, offset] : entries) {
      put_le<std::uint64_t>(c, time);
      put_le<std::uint64_t>(c, offset);
    }
    put_record(pending_, Opcode::kMessageIndex, c);
  }
  ci.message_index_length = offset_ + pending_.size() - index_start;
  chunks_.push_back(std::move(ci));
  ++statistics_.chunk_count;
  chunk_records_.clear();
  chunk_index_.clear();
  // A long recording's chunks are similar in size: keep the buffer, not a huge one.
  if (chunk_records_.capacity() > 4 * options_.chunk_size) chunk_records_.shrink_to_fit();
}

void Writer::write_out(std::string& bytes) {
  // After a failed write the file may end in part of a record: writing more after it would
  // only make a file whose end no reader can find.
  if (write_failed_) throw Error(path_ + ": an earlier write failed; nothing more is written");
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      write_failed_ = true;
      throw Error(path_ + ": write failed: " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  data_crc_ = crc32(bytes.data(), bytes.size(), data_crc_);
  offset_ += bytes.size();
  bytes.clear();
}

void Writer::sync() {
  const int fd = fd_;
  if (options_.sync && fd >= 0 && ::fdatasync(fd) != 0 && errno != EINVAL) {
    throw Error(path_ + ": fdatasync failed: " + std::strerror(errno));
  }
}

void Writer::flush() {
  if (closed_) return;
  write_pending();
  sync();
}

void Writer::write_pending() {
  if (closed_) return;
  close_chunk();
  if (!pending_.empty()) write_out(pending_);
}

void Writer::close() {
  if (closed_ || fd_ < 0 || write_failed_) return;
  close_chunk();
  write_out(pending_);
  closed_ = true;

  std::string tail;
  std::string data_end;
  put_le<std::uint32_t>(data_end, data_crc_);
  put_record(tail, Opcode::kDataEnd, data_end);

  const std::uint64_t summary_start = offset_ + tail.size();
  struct Group {
    Opcode op;
    std::uint64_t start;
    std::uint64_t length;
  };
  std::vector<Group> groups;
  const auto group = [&](Opcode op, const auto& append) {
    const std::uint64_t start = offset_ + tail.size();
    append();
    const std::uint64_t length = offset_ + tail.size() - start;
    if (length > 0) groups.push_back({op, start, length});
  };
  group(Opcode::kSchema, [&] {
    for (const Schema& s : schemas_) tail += schema_record(s);
  });
  group(Opcode::kChannel, [&] {
    for (const Channel& ch : channels_) tail += channel_record(ch);
  });
  group(Opcode::kStatistics, [&] {
    std::string c;
    put_le<std::uint64_t>(c, statistics_.message_count);
    put_le<std::uint16_t>(c, static_cast<std::uint16_t>(schemas_.size()));
    put_le<std::uint32_t>(c, static_cast<std::uint32_t>(channels_.size()));
    put_le<std::uint32_t>(c, 0);  // attachments
    put_le<std::uint32_t>(c, statistics_.metadata_count);
    put_le<std::uint32_t>(c, statistics_.chunk_count);
    put_le<std::uint64_t>(c, statistics_.message_start_time);
    put_le<std::uint64_t>(c, statistics_.message_end_time);
    put_u16_u64_map(c, statistics_.channel_message_counts);
    put_record(tail, Opcode::kStatistics, c);
  });
  group(Opcode::kMetadataIndex, [&] {
    for (std::size_t i = 0; i < metadata_offsets_.size(); ++i) {
      std::string c;
      put_le<std::uint64_t>(c, metadata_offsets_[i].first);
      put_le<std::uint64_t>(c, metadata_offsets_[i].second);
      put_string(c, metadata_names_[i]);
      put_record(tail, Opcode::kMetadataIndex, c);
    }
  });
  group(Opcode::kChunkIndex, [&] {
    for (const ChunkIndex& ci : chunks_) {
      std::string c;
      put_le<std::uint64_t>(c, ci.message_start_time);
      put_le<std::uint64_t>(c, ci.message_end_time);
      put_le<std::uint64_t>(c, ci.chunk_start_offset);
      put_le<std::uint64_t>(c, ci.chunk_length);
      put_u16_u64_map(c, ci.message_index_offsets);
      put_le<std::uint64_t>(c, ci.message_index_length);
      put_string(c, ci.compression);
      put_le<std::uint64_t>(c, ci.compressed_size);
      put_le<std::uint64_t>(c, ci.uncompressed_size);
      put_record(tail, Opcode::kChunkIndex, c);
    }
  });
  const std::uint64_t summary_offset_start = offset_ + tail.size();
  for (const Group& g : groups) {
    std::string c;
    detail::put_u8(c, static_cast<std::uint8_t>(g.op));
    put_le<std::uint64_t>(c, g.start);
    put_le<std::uint64_t>(c, g.length);
    put_record(tail, Opcode::kSummaryOffset, c);
  }
  // The footer: its CRC covers the summary up to its own summary_offset_start field.
  const std::size_t summary_at = static_cast<std::size_t>(summary_start - offset_);
  detail::put_u8(tail, static_cast<std::uint8_t>(Opcode::kFooter));
  put_le<std::uint64_t>(tail, 8 + 8 + 4);
  put_le<std::uint64_t>(tail, summary_offset_start > summary_start ? summary_start : 0);
  put_le<std::uint64_t>(tail, groups.empty() ? 0 : summary_offset_start);
  put_le<std::uint32_t>(tail, crc32(tail.data() + summary_at, tail.size() - summary_at));
  tail.append(reinterpret_cast<const char*>(kMagic.data()), kMagic.size());
  write_out(tail);
  sync();
  if (::close(fd_.exchange(-1)) != 0) {
    throw Error(path_ + ": close failed: " + std::strerror(errno));
  }
}

ReadReport copy(const std::string& in, const std::string& out, WriterOptions options) {
  options.library = options.library.empty() ? "teleop-dds copy" : options.library;
  auto writer = std::make_unique<Writer>(out, options);
  try {
    std::map<std::uint16_t, std::uint16_t> schemas;  // id in `in` -> id in `out`
    std::map<std::uint16_t, std::uint16_t> channels;
    const auto add_schema = [&](const Schema& s) {
      if (schemas.count(s.id) == 0) schemas[s.id] = writer->add_schema(s.name, s.encoding, s.data);
    };
    const auto add_channel = [&](const Channel& c, const Schema* s) {
      if (channels.count(c.id) != 0) return;
      if (s != nullptr) add_schema(*s);
      channels[c.id] = writer->add_channel(s == nullptr ? 0 : schemas.at(s->id), c.topic,
                                           c.message_encoding, c.metadata);
    };
    ReadReport r = read(in, [&](const MessageView& m) {
      add_channel(*m.channel, m.schema);
      writer->write(channels.at(m.channel->id), m.sequence, m.log_time, m.publish_time, m.data);
    });
    for (const auto& [id, s] : r.schemas) add_schema(s);
    for (const auto& [id, c] : r.channels) {
      const auto s = r.schemas.find(c.schema_id);
      add_channel(c, s == r.schemas.end() ? nullptr : &s->second);
    }
    for (const Metadata& m : r.metadata) writer->add_metadata(m.name, m.values);
    writer->close();
    return r;
  } catch (...) {
    writer.reset();
    std::error_code ec;
    std::filesystem::remove(out, ec);
    throw;
  }
}

}  // namespace teleop::mcap

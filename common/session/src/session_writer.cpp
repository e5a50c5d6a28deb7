#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>

#include "check.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/time.hpp"
#include "teleop/session/session.hpp"

namespace teleop::session {
namespace {

using csv::append_number;
using csv::append_text;

constexpr std::size_t kUnset = std::numeric_limits<std::size_t>::max();

std::string iso_utc(std::int64_t realtime) {
  const std::time_t t = static_cast<std::time_t>(realtime / kNsPerS);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

void append_header(std::string& line, const Header& h, std::int64_t recv_ns) {
  append_number(line, recv_ns);
  line.push_back(',');
  append_number(line, static_cast<std::uint64_t>(h.seq()));
  line.push_back(',');
  append_number(line, static_cast<std::int64_t>(h.stamp_ns()));
  line.push_back(',');
  append_number(line, static_cast<std::int64_t>(h.origin_stamp_ns()));
  line.push_back(',');
  append_text(line, h.source().c_str());
}

void append_numbers(std::string& line, const auto& values) {
  for (double v : values) {
    line.push_back(',');
    append_number(line, v);
  }
}

void append_pose(std::string& line, const Pose& p) {
  append_numbers(line, std::array<double, 7>{p.position().x(), p.position().y(),
                                            p.position().z(), p.orientation().w(),
                                            p.orientation().x(), p.orientation().y(),
                                            p.orientation().z()});
}

// Per type: the columns after the header's, the width of its sequence, and the row.
std::string columns(TopicId id, std::size_t width) {
  std::string c = "recv_ns,seq,stamp_ns,origin_stamp_ns,source";
  const auto numbered = [&](const char* prefix, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) c += "," + std::string(prefix) + std::to_string(i);
  };
  switch (id) {
    case TopicId::kGlove: c += ",model,performed"; numbered("v", width); break;
    case TopicId::kWrist: c += ",px,py,pz,qw,qx,qy,qz,deadman"; break;
    case TopicId::kHandCommand:
      c += ",mode,grasp_type,progress";
      numbered("alpha", 9);
      numbered("j", width);
      break;
    case TopicId::kArmCommand: c += ",px,py,pz,qw,qx,qy,qz,engaged"; break;
    case TopicId::kHandState: c += ",status,applied_command_seq"; numbered("j", width); break;
    case TopicId::kArmState:
      c += ",status,applied_command_seq,px,py,pz,qw,qx,qy,qz";
      numbered("j", width);
      break;
  }
  return c + "\n";
}

std::size_t width_of(const GloveSample& s) { return s.values().size(); }
std::size_t width_of(const WristPose&) { return 0; }
std::size_t width_of(const HandCommand& s) { return s.joints().size(); }
std::size_t width_of(const ArmCommand&) { return 0; }
std::size_t width_of(const HandState& s) { return s.joints().size(); }
std::size_t width_of(const ArmState& s) { return s.joints().size(); }

void append_body(std::string& line, const GloveSample& s) {
  line += ',';
  line += glove_model_name(s.model());
  line += ',';
  append_number(line, static_cast<std::int64_t>(s.performed()));
  append_numbers(line, s.values());
}
void append_body(std::string& line, const WristPose& s) {
  append_pose(line, s.pose());
  line += s.deadman() ? ",1" : ",0";
}
void append_body(std::string& line, const HandCommand& s) {
  line += ',';
  line += mapping_mode_name(s.mode());
  line += ',';
  append_number(line, static_cast<std::int64_t>(s.grasp_type()));
  line += ',';
  append_number(line, s.progress());
  append_numbers(line, s.alpha());
  append_numbers(line, s.joints());
}
void append_body(std::string& line, const ArmCommand& s) {
  append_pose(line, s.target());
  line += s.engaged() ? ",1" : ",0";
}
void append_body(std::string& line, const HandState& s) {
  line += ',';
  line += hand_status_name(s.status());
  line += ',';
  append_number(line, static_cast<std::uint64_t>(s.applied_command_seq()));
  append_numbers(line, s.joints());
}
void append_body(std::string& line, const ArmState& s) {
  line += ',';
  line += arm_status_name(s.status());
  line += ',';
  append_number(line, static_cast<std::uint64_t>(s.applied_command_seq()));
  append_pose(line, s.ee_pose());
  append_numbers(line, s.joints());
}

}  // namespace

struct SessionWriter::TopicFile {
  std::string path;
  int fd = -1;
  std::mutex mutex;     // guards the rows: pending, width, summary, counter, closed
  std::mutex io_mutex;  // guards the file: one writer of fd at a time
  std::string pending;
  bool closed = false;
  std::size_t width = kUnset;
  TopicSummary summary;
  detail::SeqCounter counter;

  ~TopicFile() {
    if (fd >= 0) ::close(fd);
  }
  // Takes the pending rows and writes them outside `mutex`, so that the readers adding rows
  // never wait for the disk (an fdatasync can take tens of ms).
  void write_pending() {
    const std::lock_guard io(io_mutex);
    std::string out;
    {
      const std::lock_guard lock(mutex);
      out.swap(pending);
    }
    if (fd < 0 || out.empty()) return;
    std::size_t done = 0;
    while (done < out.size()) {
      const ssize_t n = ::write(fd, out.data() + done, out.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        throw Error(path + ": write failed: " + std::strerror(errno));
      }
      done += static_cast<std::size_t>(n);
    }
    if (::fdatasync(fd) != 0 && errno != EINVAL) {
      throw Error(path + ": fdatasync failed: " + std::strerror(errno));
    }
  }
};

double TopicSummary::rate_hz() const {
  if (samples < 2 || last_recv_ns <= first_recv_ns) return 0.0;
  // Unsigned: exact, and no overflow for receive times read back from a corrupt file.
  return static_cast<double>(samples - 1) * 1e9 /
         static_cast<double>(static_cast<std::uint64_t>(last_recv_ns) -
                             static_cast<std::uint64_t>(first_recv_ns));
}

SessionWriter::SessionWriter(std::string dir, RecordingInfo recording)
    : dir_(std::move(dir)), info_(std::move(recording)), start_ns_(realtime_ns()) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir_, ec)) {
    if (!fs::is_directory(dir_, ec)) throw Error(dir_ + ": exists and is not a folder");
    if (!fs::is_empty(dir_, ec)) {
      throw Error(dir_ + ": the folder is not empty; choose a new session folder");
    }
  } else if (!fs::create_directories(dir_, ec)) {
    throw Error(dir_ + ": cannot create the session folder: " + ec.message());
  }
  if (info_.topics.empty()) throw Error(dir_ + ": no topics to record");
  for (TopicId id : info_.topics) {
    auto f = std::make_unique<TopicFile>();
    f->path = dir_ + "/" + info(id).file;
    f->summary.id = id;
    f->fd = ::open(f->path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (f->fd < 0) throw Error(f->path + ": cannot create: " + std::strerror(errno));
    files_[static_cast<std::size_t>(id)] = std::move(f);
  }
  write_manifest(false, start_ns_);
}

SessionWriter::~SessionWriter() {
  try {
    finish();
  } catch (const std::exception& e) {
    // After a failed flush() (a full disk) the caller reported that error; this is its echo.
    if (!failed_) log::error("session ", dir_, ": ", e.what());
  }
}

template <typename Sample>
void SessionWriter::add_row(TopicId id, const Sample& s, std::int64_t recv_ns) {
  TopicFile* f = files_[static_cast<std::size_t>(id)].get();
  if (f == nullptr) return;  // not a recorded topic
  const std::lock_guard lock(f->mutex);
  if (f->closed) return;  // finished
  const std::size_t width = width_of(s);
  if (f->width == kUnset) {
    f->width = width;
    f->pending += columns(id, width);
  } else if (width != f->width) {
    ++f->summary.width_mismatch;
    return;
  }
  append_header(f->pending, s.header(), recv_ns);
  append_body(f->pending, s);
  f->pending += '\n';
  (void)f->counter.count(f->summary, s.header().source().to_string(), s.header().seq(), recv_ns);
}

void SessionWriter::add(const GloveSample& s, std::int64_t t) { add_row(TopicId::kGlove, s, t); }
void SessionWriter::add(const WristPose& s, std::int64_t t) { add_row(TopicId::kWrist, s, t); }
void SessionWriter::add(const HandCommand& s, std::int64_t t) {
  add_row(TopicId::kHandCommand, s, t);
}
void SessionWriter::add(const ArmCommand& s, std::int64_t t) {
  add_row(TopicId::kArmCommand, s, t);
}
void SessionWriter::add(const HandState& s, std::int64_t t) { add_row(TopicId::kHandState, s, t); }
void SessionWriter::add(const ArmState& s, std::int64_t t) { add_row(TopicId::kArmState, s, t); }

void SessionWriter::flush() {
  try {
    for (auto& f : files_) {
      if (f) f->write_pending();
    }
  } catch (const Error&) {
    failed_ = true;
    throw;
  }
}

std::vector<TopicSummary> SessionWriter::finish() {
  const std::lock_guard finish_lock(finish_mutex_);
  if (!finished_) {
    finished_ = true;
    for (auto& f : files_) {
      if (!f) continue;
      {
        const std::lock_guard lock(f->mutex);
        f->closed = true;
        if (f->width == kUnset) f->pending += columns(f->summary.id, 0);  // no sample came
      }
      f->write_pending();
      const std::lock_guard io(f->io_mutex);
      ::close(f->fd);
      f->fd = -1;
    }
    write_manifest(true, realtime_ns());
  }
  return summary();
}

std::vector<TopicSummary> SessionWriter::summary() const {
  std::vector<TopicSummary> out;
  for (const auto& f : files_) {
    if (!f) continue;
    const std::lock_guard lock(f->mutex);
    out.push_back(f->summary);
  }
  return out;
}

void SessionWriter::write_manifest(bool complete, std::int64_t end_ns) {
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "format" << YAML::Value << "teleop-session";
  y << YAML::Key << "version" << YAML::Value << 1;
  y << YAML::Key << "status" << YAML::Value << (complete ? "complete" : "recording");
  y << YAML::Key << "created" << YAML::Value << iso_utc(start_ns_);
  y << YAML::Key << "start_ns" << YAML::Value << start_ns_;
  if (complete) {
    y << YAML::Key << "duration_s" << YAML::Value
      << static_cast<double>(end_ns - start_ns_) * 1e-9;
  }
  y << YAML::Key << "host" << YAML::Value << info_.host;
  y << YAML::Key << "domain" << YAML::Value << info_.domain;
  y << YAML::Key << "qos" << YAML::Value << info_.qos;
  y << YAML::Key << "teleop_version" << YAML::Value << info_.teleop_version;
  y << YAML::Key << "topics" << YAML::Value << YAML::BeginSeq;
  for (const auto& f : files_) {
    if (!f) continue;
    const TopicInfo& t = info(f->summary.id);
    y << YAML::BeginMap;
    y << YAML::Key << "topic" << YAML::Value << t.topic;
    y << YAML::Key << "type" << YAML::Value << t.type;
    y << YAML::Key << "file" << YAML::Value << t.file;
    if (complete) {
      const TopicSummary& s = f->summary;
      y << YAML::Key << "samples" << YAML::Value << s.samples;
      y << YAML::Key << "lost" << YAML::Value << s.lost;
      y << YAML::Key << "gaps" << YAML::Value << s.gaps;
      y << YAML::Key << "width_mismatch" << YAML::Value << s.width_mismatch;
      y << YAML::Key << "rate_hz" << YAML::Value << s.rate_hz();
    }
    y << YAML::EndMap;
  }
  y << YAML::EndSeq << YAML::EndMap;
  const std::string path = dir_ + "/manifest.yaml";
  write_file_atomic(path,
                    "# teleop-dds session (docs/session.md)\n" + std::string(y.c_str()) + "\n");
}

}  // namespace teleop::session

// teleop-mapper: glove samples -> hand commands, wrist poses -> arm commands.
// The hand mapping is teleop::pipeline's HandPipeline (pure code, the same object teleop-map
// runs) and the wrist mapping teleop::mapping's; this component only moves samples between
// DDS and them.

#include <atomic>
#include <mutex>
#include <optional>
#include <string>

#include "teleop/app/app.hpp"
#include "teleop/config/mapping_config.hpp"
#include "teleop/core/demand.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/mapping/relative_wrist.hpp"
#include "teleop/mapping/wrist.hpp"
#include "teleop/pipeline/hand_pipeline.hpp"

namespace teleop::mapper {
namespace {

class MapperComponent {
 public:
  /// @throws teleop::ConfigError (a bad mapping or model file, HandPipeline).
  MapperComponent(const config::MappingConfig& config, const std::string& mapping,
                  const std::string& config_file, const dds::ParticipantOptions& options)
      : config_(config),
        hand_(mapping, config, config_file),
        name_(options.name),
        wrist_mapping_(config.wrist),
        participant_(options),
        hand_writer_(participant_, dds::kHandCommand),
        arm_writer_(participant_, dds::kArmCommand),
        glove_reader_(participant_, dds::kGlove,
                      [this](const GloveSample& s, const dds::SampleMeta&) { on_glove(s); }),
        wrist_reader_(participant_, dds::kWrist,
                      [this](const WristPose& s, const dds::SampleMeta&) { on_wrist(s); }),
        arm_state_reader_(participant_, dds::kArmState,
                          [this](const ArmState& s, const dds::SampleMeta&) { on_arm_state(s); }) {}
  MapperComponent(const MapperComponent&) = delete;
  MapperComponent& operator=(const MapperComponent&) = delete;

  void run() {
    log::info("mapping ", dds::kGlove.name, " -> ", dds::kHandCommand.name, " (", hand_.mapping(),
              " mapping) and ", dds::kWrist.name, " -> ", dds::kArmCommand.name,
              " (QoS: ", participant_.qos_source(), ")");
    while (!wait_for_shutdown(kNsPerS)) {
    }
    log::info("mapped ", hand_seq_.load(), " glove samples (", pose_samples_.load(),
              " in pose mode) and ", arm_seq_.load(),
              " wrist samples; rejected ", rejected_glove_.load(), " glove and ",
              rejected_wrist_.load(), " wrist samples; ", anchors_.load(),
              " dead-man presses anchored, ", waiting_for_arm_.load(),
              " wrist samples before any arm state");
  }

 private:
  /// One glove sample through the pipeline teleop-map runs, timed by the glove's stamp; its
  /// state is guarded in case the reader ever calls back from more than one thread.
  void on_glove(const GloveSample& in) {
    // The IDL's models are the glove kinds, number for number; a number that is none of
    // them is read by no mapping (kWrongGlove).
    const auto glove = static_cast<pipeline::GloveKind>(in.model());
    HandCommand out;
    {
      const std::lock_guard<std::mutex> lock(hand_mutex_);
      switch (hand_.step(glove, in.values(), in.header().stamp_ns(), hand_out_)) {
        case pipeline::StepStatus::kOk:
          break;
        case pipeline::StepStatus::kWrongGlove:
          return reject_glove(in, hand_.glove() == pipeline::GloveKind::kJointAngles20
                                      ? "not 20 glove joint angles"
                                      : "not a raw CyberGlove");
        case pipeline::StepStatus::kBadValues:
          return reject_glove(in, "wrong value count or non-finite value");
      }
      switch (hand_out_.mode) {
        case pipeline::CommandMode::kJoint:
          out.mode(MODE_JOINT);
          break;
        case pipeline::CommandMode::kPose:
          out.mode(MODE_POSE);
          break;
        case pipeline::CommandMode::kGesture:
          out.mode(MODE_GESTURE);
          break;
        case pipeline::CommandMode::kDirect:
          out.mode(MODE_DIRECT);
          break;
        case pipeline::CommandMode::kUnknown:
          TELEOP_UNREACHABLE("the pipeline yields one of the mappings' modes");
      }
      out.grasp_type(hand_out_.grasp_type);
      out.progress(hand_out_.progress);
      out.alpha(hand_out_.alpha);
      out.joints(hand_out_.joints);
    }
    fill_header(out.header(), hand_seq_, in.header().origin_stamp_ns());
    if (out.mode() == MODE_POSE) ++pose_samples_;
    if (!hand_writer_.write(out)) log::warn("hand command write failed");
  }

  /// The relative wrist mapping anchors on the arm's pose at each dead-man press: the
  /// latest ee_pose teleop/arm/state reported (none yet: the press holds until one arrives).
  void on_arm_state(const ArmState& s) {
    const auto& p = s.ee_pose().position();
    const auto& q = s.ee_pose().orientation();
    const std::lock_guard<std::mutex> lock(wrist_mutex_);
    arm_pose_ = mapping::ArmPose{Eigen::Vector3d(p.x(), p.y(), p.z()),
                                 Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z())};
  }

  void on_wrist(const WristPose& in) {
    const auto& p = in.pose().position();
    const auto& q = in.pose().orientation();
    const mapping::WristPoseInput wrist{Eigen::Vector3d(p.x(), p.y(), p.z()),
                                        Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()),
                                        in.deadman()};
    std::optional<mapping::ArmTarget> target;
    const char* why = "non-finite or non-unit pose";
    if (config_.wrist.mode == mapping::WristMode::kAbsolute) {
      target = mapping::absolute_wrist_mapping(wrist, config_.wrist);
    } else {
      const std::lock_guard<std::mutex> lock(wrist_mutex_);
      const mapping::RelativeWristResult r =
          wrist_mapping_.step(wrist, arm_pose_, in.header().stamp_ns());
      if (r.status == mapping::WristStatus::kOk) {
        target = r.target;
        if (r.anchored) ++anchors_;
      } else if (r.status == mapping::WristStatus::kNoArmPose) {
        ++waiting_for_arm_;
        return;  // nothing to command yet: the arm server holds its start configuration
      }
    }
    if (!target) {
      if (rejected_wrist_++ % 100 == 0) {
        log::warn("rejected wrist sample seq ", in.header().seq(), " from ", in.header().source(),
                  ": ", why);
      }
      return;
    }
    ArmCommand out;
    fill_header(out.header(), arm_seq_, in.header().origin_stamp_ns());
    out.target().position().x(target->position.x());
    out.target().position().y(target->position.y());
    out.target().position().z(target->position.z());
    out.target().orientation().w(target->orientation.w());
    out.target().orientation().x(target->orientation.x());
    out.target().orientation().y(target->orientation.y());
    out.target().orientation().z(target->orientation.z());
    out.engaged(target->engaged);
    if (!arm_writer_.write(out)) log::warn("arm command write failed");
  }

  void reject_glove(const GloveSample& in, const char* why) {
    if (rejected_glove_++ % 100 == 0) {
      log::warn("rejected glove sample seq ", in.header().seq(), " from ", in.header().source(),
                ": ", why, " (", in.values().size(), " values)");
    }
  }

  void fill_header(Header& h, std::atomic<std::uint64_t>& seq, std::int64_t origin) {
    h.seq(seq++);
    h.stamp_ns(realtime_ns());
    h.origin_stamp_ns(origin);
    h.source(name_);
  }

  config::MappingConfig config_;
  std::mutex hand_mutex_;  // guards the two below
  pipeline::HandPipeline hand_;
  pipeline::HandOutput hand_out_;
  std::string name_;
  std::atomic<std::uint64_t> hand_seq_{0};
  std::atomic<std::uint64_t> arm_seq_{0};
  std::atomic<std::uint64_t> pose_samples_{0};
  std::atomic<std::uint64_t> rejected_glove_{0};
  std::atomic<std::uint64_t> rejected_wrist_{0};
  std::atomic<std::uint64_t> anchors_{0};
  std::atomic<std::uint64_t> waiting_for_arm_{0};
  std::mutex wrist_mutex_;                     // guards the two below
  mapping::RelativeWristMapping wrist_mapping_;
  std::optional<mapping::ArmPose> arm_pose_;   // latest teleop/arm/state ee_pose
  // DDS entities last: readers call back into the members above, and are destroyed first.
  dds::Participant participant_;
  dds::Writer<HandCommandPubSubType> hand_writer_;
  dds::Writer<ArmCommandPubSubType> arm_writer_;
  dds::Reader<GloveSamplePubSubType> glove_reader_;
  dds::Reader<WristPosePubSubType> wrist_reader_;
  dds::Reader<ArmStatePubSubType> arm_state_reader_;
};

}  // namespace
}  // namespace teleop::mapper

int main(int argc, char** argv) {
  using namespace teleop;
  using namespace teleop::mapper;
  CLI::App cli{"teleop-mapper: glove -> teleop/hand/command, wrist -> teleop/arm/command"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  std::string mapping = "hybrid";
  cli.add_option("--mapping", mapping,
                 "hand mapping: joint (paper 1, Algorithms 1-4), fuzzy (grasp recognition + "
                 "pose mapping only), hybrid (Section V, switched as the config's hybrid "
                 "section says); paper 2 on 20 glove joint angles: gesture (SVM gesture, "
                 "progress regression, waypoint playback), direct (finger-group MLPs); models "
                 "and waypoints from the config's gesture/direct sections "
                 "(config/mapping/adapt_manus.yaml)")
      ->check(CLI::IsMember({"joint", "fuzzy", "hybrid", "gesture", "direct"}))
      ->capture_default_str();
  std::string calibration;
  cli.add_option("--calibration", calibration,
                 "glove calibration: a file written by teleop-calibrate, or a user name "
                 "(config/calibration/USER.yaml); replaces the config's calibration section");
  return app::run(cli, argc, argv, "mapper", common, [&] {
    config::MappingConfig config = config::load_mapping_config(common.config);
    log::info("calibration: ",
              config::apply_calibration_option(calibration, common.config, config));
    MapperComponent mapper(config, mapping, common.config,
                           {common.domain, common.qos, app::instance_name(common, "mapper")});
    mapper.run();
    return app::kExitOk;
  });
}

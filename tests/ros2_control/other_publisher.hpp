#pragma once
// A second writer on a ros2_control command topic (std_msgs/msg/Float64MultiArray), in a
// Fast DDS participant of its own: what an rqt slider or a second teleop node is to the
// backends, which must report it.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <string>

#include <teleop/idl/ros2_std/standard_msgsPubSubTypes.h>

namespace teleop::ros2_control {

/// A second writer on the command topic, in a participant of its own.
class OtherPublisher {
 public:
  OtherPublisher(int domain, const std::string& topic) {
    namespace fdds = eprosima::fastdds::dds;
    auto* f = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos qos = f->get_default_participant_qos();
    qos.transport().use_builtin_transports = true;
    participant_ = f->create_participant(static_cast<fdds::DomainId_t>(domain), qos);
    fdds::TypeSupport type(new std_msgs::msg::dds_::Float64MultiArray_PubSubType());
    type.register_type(participant_);
    fdds::Topic* t =
        participant_->create_topic(topic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::Publisher* p = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    fdds::DataWriterQos wqos = p->get_default_datawriter_qos();
    wqos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    wqos.data_sharing().off();
    writer_ = p->create_datawriter(t, wqos);
  }
  ~OtherPublisher() { remove(); }
  void remove() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->delete_participant(
        participant_);
    participant_ = nullptr;
  }
  bool ok() const { return writer_ != nullptr; }

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace teleop::ros2_control

// The one translation unit that compiles the writers and readers of the project's topic
// types (participant.hpp declares them extern).
#include "teleop/dds/participant.hpp"

namespace teleop::dds {

#define TELEOP_DDS_INSTANTIATE(T)                   \
  template class DelayLine<teleop::T>;              \
  template class Writer<teleop::T##PubSubType>;     \
  template class Reader<teleop::T##PubSubType>;
TELEOP_DDS_ENDPOINTS(TELEOP_DDS_INSTANTIATE)
#undef TELEOP_DDS_INSTANTIATE

}  // namespace teleop::dds

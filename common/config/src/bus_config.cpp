#include "teleop/config/bus_config.hpp"

namespace teleop::config {

void read_bus_config(ConfigNode can_section, can::BusConfig& out) {
  can_section.get<std::string>("interface", out.interface, one_of({"udp"}));
  can_section.get<int>("host_port", out.host_port, int_in_range(0, 65534));
  can_section.finish();
}

}  // namespace teleop::config

#include "teleop/config/bus_config.hpp"

namespace teleop::config {

void read_bus_config(ConfigNode can_section, can::BusConfig& out) {
  can_section.get<std::string>("interface", out.interface, one_of({"auto", "socketcan", "udp"}));
  can_section.get<std::string>("device", out.device, [](const std::string& d) {
    return !d.empty() && d.size() < 16 ? std::string{} : "an interface name of 1 to 15 characters";
  });
  can_section.get<int>("host_port", out.host_port, int_in_range(0, 65534));
  can_section.finish();
}

}  // namespace teleop::config

#include "teleop/config/bus_config.hpp"

namespace teleop::config {

void read_bus_config(ConfigNode can_section, can::BusConfig& out) {
  can_section.get<std::string>("interface", out.interface, one_of({"auto", "socketcan", "udp"}));
  can_section.get<std::string>("device", out.device, [](const std::string& d) {
    return !d.empty() && d.size() < 16 ? std::string{} : "an interface name of 1 to 15 characters";
  });
  can_section.get<int>("host_port", out.host_port, int_in_range(0, 65534));
  can_section.finish();
  // Named and absent: an error now, not a silent fallback to the UDP bus at open.
  if (!can::missing_device_problem(out).empty()) {
    can_section.fail("device", "'" + out.device + "', which does not exist",
                     "an existing SocketCAN interface (only the default " +
                         std::string(can::kDefaultDevice) +
                         " falls back to simulated CAN over UDP; interface: udp selects it)");
  }
}

}  // namespace teleop::config

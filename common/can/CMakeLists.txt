# CAN: the hand protocol codec (pure) and bus transports.
add_library(teleop_can STATIC
  src/bus_config.cpp
  src/codec.cpp
  src/socketcan_bus.cpp
  src/udp_loopback_bus.cpp)
add_library(teleop::can ALIAS teleop_can)
target_include_directories(teleop_can PUBLIC include)
target_link_libraries(teleop_can PUBLIC teleop::core PRIVATE teleop::warnings)

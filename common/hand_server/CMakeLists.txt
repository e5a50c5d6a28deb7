# The hand server's control (docs/architecture.md): HandController, the fail-safe state machine
# with the setpoint limits (saturation, speed, rate) over any teleop::hardware::HandHardware,
# and CanHand, the project's CAN hand protocol as that hardware; the server's config file and
# its count of lost commands. Pure code but for the bus that CanHand is given: time is an
# argument.
add_library(teleop_hand_server STATIC
  src/can_hand.cpp
  src/hand_controller.cpp
  src/hand_server_config.cpp)
add_library(teleop::hand_server ALIAS teleop_hand_server)
target_include_directories(teleop_hand_server PUBLIC include)
target_link_libraries(teleop_hand_server PUBLIC teleop::hardware teleop::hand teleop::can
                      PRIVATE teleop::core teleop::config teleop::warnings)

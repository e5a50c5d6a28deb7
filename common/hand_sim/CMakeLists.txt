# The hand side of the project's CAN protocol (docs/can-protocol.md): SimulatedCanHand, the
# SIMULATED SAH or ADAPT at the far end of the bus that teleop-hand-sim runs. Pure code but for
# the bus it is given: time is an argument, so tests drive it with an injected clock.
add_library(teleop_hand_sim STATIC
  src/simulated_can_hand.cpp)
add_library(teleop::hand_sim ALIAS teleop_hand_sim)
target_include_directories(teleop_hand_sim PUBLIC include)
target_link_libraries(teleop_hand_sim PUBLIC teleop::hand teleop::can teleop::config
                      PRIVATE teleop::core teleop::warnings)

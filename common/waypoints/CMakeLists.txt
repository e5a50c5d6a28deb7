# teleop-waypoints' editor (docs/waypoints.md): the pure editing state machine, the key
# decoder and the screen, and the raw terminal it runs in.
add_library(teleop_waypoints STATIC
  src/editor.cpp
  src/screen.cpp
  src/terminal.cpp)
add_library(teleop::waypoints ALIAS teleop_waypoints)
target_include_directories(teleop_waypoints PUBLIC include)
target_link_libraries(teleop_waypoints PUBLIC teleop::core teleop::gesture PRIVATE teleop::warnings)

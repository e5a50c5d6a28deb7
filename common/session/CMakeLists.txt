# Recorded sessions as data: one CSV per topic and a YAML manifest, written crash-safe and
# read back with file and line on every error (docs/session.md).
add_library(teleop_session STATIC
  src/check.cpp
  src/session_reader.cpp
  src/session_writer.cpp)
add_library(teleop::session ALIAS teleop_session)
target_include_directories(teleop_session PUBLIC include)
target_link_libraries(teleop_session PUBLIC teleop::idl teleop::core teleop::csv
                      PRIVATE teleop::config yaml-cpp teleop::warnings)

# What every executable's main shares: the common flags, error reporting, exit codes, and the
# command-line options of a config table (field_options.hpp).
add_library(teleop_app STATIC
  src/app.cpp)
add_library(teleop::app ALIAS teleop_app)
target_include_directories(teleop_app PUBLIC include)
target_link_libraries(teleop_app PUBLIC teleop::core teleop::yaml CLI11::CLI11 PRIVATE teleop::warnings)

add_library(teleop_core STATIC
  src/demand.cpp
  src/error.cpp
  src/file.cpp
  src/format.cpp
  src/histogram.cpp
  src/log.cpp
  src/seq_window.cpp
  src/shutdown.cpp
  src/stats.cpp
  src/time.cpp)
add_library(teleop::core ALIAS teleop_core)
target_include_directories(teleop_core PUBLIC include)
target_link_libraries(teleop_core PUBLIC Threads::Threads PRIVATE teleop::warnings)

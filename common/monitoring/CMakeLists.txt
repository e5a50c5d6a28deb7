# teleop-monitor's statistics, live state, trace file and summary (docs/webview.md): losses
# and latency per topic, the recognition's confusion matrix, the arm's tracking error, whom
# the servers obey, the headset's latency. Pure but for the trace's writer thread and file.
find_package(Threads REQUIRED)
add_library(teleop_monitoring STATIC src/stats.cpp src/live_state.cpp src/trace.cpp
            src/summary.cpp)
add_library(teleop::monitoring ALIAS teleop_monitoring)
target_include_directories(teleop_monitoring PUBLIC include)
target_link_libraries(teleop_monitoring PUBLIC teleop::idl teleop::core teleop::evaluation
                      teleop::webview nlohmann_json::nlohmann_json
                      PRIVATE teleop::session teleop::gesture teleop::mapping teleop::dds
                      Threads::Threads teleop::warnings)

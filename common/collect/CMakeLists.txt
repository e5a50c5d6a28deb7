# teleop-collect's protocol and the state machine that labels the glove samples of each
# prompt (docs/dataset.md, "Collecting"), and teleop-collect's loop as a pure core (its timers
# and what it logs). Pure: no clock, no file, no DDS.
add_library(teleop_collect STATIC src/collector.cpp src/collect_loop.cpp src/prompt_text.cpp)
add_library(teleop::collect ALIAS teleop_collect)
target_include_directories(teleop_collect PUBLIC include)
target_link_libraries(teleop_collect PUBLIC teleop::core teleop::dataset PRIVATE teleop::warnings)

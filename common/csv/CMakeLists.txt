# The project's one CSV reader and writer helpers: file and line on every error, a UTF-8 byte
# order mark skipped, a file cut mid-line read up to its last whole line, numbers parsed whole
# with std::from_chars and range-checked (docs/session.md, "Reading").
add_library(teleop_csv STATIC src/csv.cpp)
add_library(teleop::csv ALIAS teleop_csv)
target_include_directories(teleop_csv PUBLIC include)
target_link_libraries(teleop_csv PUBLIC teleop::core PRIVATE teleop::warnings)

# MCAP files (the published MCAP format, docs/foxglove.md): a writer of chunked, indexed files
# that a killed writer leaves readable up to its last whole chunk, and a reader of whole and
# cut files that names what it dropped. Pure format code: no DDS, no types of the project.
add_library(teleop_mcap STATIC src/crc32.cpp src/writer.cpp src/reader.cpp)
add_library(teleop::mcap ALIAS teleop_mcap)
target_include_directories(teleop_mcap PUBLIC include)
target_link_libraries(teleop_mcap PUBLIC teleop::core PRIVATE teleop::warnings)

# Pure mapping code: a sample in, a command out. No DDS, no clocks, no I/O. It computes in
# the SAH hand's terms (teleop::hand's profile); teleop::hand never depends on the mapping.
add_library(teleop_mapping STATIC
  src/fuzzy.cpp
  src/hybrid.cpp
  src/joint_space.cpp
  src/pose.cpp
  src/relative_wrist.cpp
  src/wrist.cpp)
add_library(teleop::mapping ALIAS teleop_mapping)
target_include_directories(teleop_mapping PUBLIC include)
target_link_libraries(teleop_mapping PUBLIC Eigen3::Eigen teleop::hand PRIVATE teleop::warnings)

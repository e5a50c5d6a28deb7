# The hand mapping pipeline that teleop-mapper (live) and teleop-map (offline) both run: one
# glove sample in, one hand command out, for every mapping (paper 1's joint, fuzzy, hybrid;
# paper 2's gesture, direct), with the configured calibration. Pure code: no DDS, no clocks;
# paper 2's models are loaded at construction, never per sample.
add_library(teleop_pipeline STATIC src/hand_pipeline.cpp)
add_library(teleop::pipeline ALIAS teleop_pipeline)
target_include_directories(teleop_pipeline PUBLIC include)
target_link_libraries(teleop_pipeline PUBLIC teleop::config teleop::mapping teleop::gesture teleop::hand
                      teleop::gloves
                      PRIVATE teleop::warnings)

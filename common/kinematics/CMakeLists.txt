# Serial-arm kinematics from DH parameters: forward kinematics, Jacobian, manipulability and
# a damped-least-squares IK step with joint limits. Pure code: no DDS, clocks or files.
add_library(teleop_kinematics STATIC
  src/arm_controller.cpp
  src/arm_model.cpp
  src/ik.cpp
  src/models.cpp)
add_library(teleop::kinematics ALIAS teleop_kinematics)
target_include_directories(teleop_kinematics PUBLIC include)
target_link_libraries(teleop_kinematics PUBLIC Eigen3::Eigen PRIVATE teleop::core teleop::warnings)

# One executable per component: a small class with an explicit lifecycle and a short main.
function(teleop_component target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE teleop::app teleop::warnings ${ARG_LIBS})
endfunction()

teleop_component(teleop-glove SOURCES glove/main.cpp
  LIBS teleop::dds teleop::config teleop::synthetic teleop::session teleop::gloves)
teleop_component(teleop-tracker SOURCES tracker/main.cpp
  LIBS teleop::dds teleop::config teleop::synthetic teleop::session teleop::deadman teleop::camera)
# Every wrist source checks each sample before it publishes it.
target_link_libraries(teleop-tracker PRIVATE teleop::wrist)
teleop_component(teleop-mapper SOURCES mapper/main.cpp
  LIBS teleop::dds teleop::config teleop::mapping teleop::pipeline)
teleop_component(teleop-hand-server SOURCES hand_server/main.cpp hand_server/stage_times.hpp
  LIBS teleop::dds teleop::config teleop::can teleop::hand teleop::hand_server teleop::hand_backends)
teleop_component(teleop-hand-sim SOURCES hand_sim/main.cpp
  LIBS teleop::config teleop::can teleop::hand teleop::hand_sim)
teleop_component(teleop-dynamixel-sim SOURCES dynamixel_sim/main.cpp
  LIBS teleop::config teleop::dynamixel teleop::hand)
teleop_component(teleop-arm-server SOURCES arm_server/main.cpp
  LIBS teleop::dds teleop::config teleop::arm)
teleop_component(teleop-map SOURCES map/main.cpp
  LIBS teleop::config teleop::pipeline teleop::session teleop::csv)
teleop_component(teleop-monitor SOURCES monitor/main.cpp
  LIBS teleop::dds teleop::config teleop::session teleop::webview teleop::monitoring
       nlohmann_json::nlohmann_json)
teleop_component(teleop-record SOURCES record/main.cpp
  LIBS teleop::dds teleop::config teleop::session teleop::mcap)
target_compile_definitions(teleop-record PRIVATE PROJECT_VERSION="${PROJECT_VERSION}")
teleop_component(teleop-calibrate SOURCES calibrate/main.cpp
  LIBS teleop::dds teleop::config teleop::calibration teleop::session teleop::gloves)
teleop_component(teleop-train SOURCES train/main.cpp
  LIBS teleop::config teleop::gesture teleop::synthetic teleop::dataset teleop::evaluation)
teleop_component(teleop-eval SOURCES eval/main.cpp
  LIBS teleop::config teleop::gesture teleop::synthetic teleop::dataset teleop::evaluation)
target_link_libraries(teleop-eval PRIVATE teleop::session teleop::hand_geometry)
teleop_component(teleop-dataset SOURCES dataset/main.cpp
  LIBS teleop::dataset)
teleop_component(teleop-waypoints SOURCES waypoints/main.cpp
  LIBS teleop::dds teleop::config teleop::session teleop::waypoints)
teleop_component(teleop-collect SOURCES collect/main.cpp
  LIBS teleop::dds teleop::config teleop::session teleop::dataset teleop::collect teleop::waypoints)
target_compile_definitions(teleop-collect PRIVATE PROJECT_VERSION="${PROJECT_VERSION}")

# The SIMULATED ros2_control node of the ros2_control backends' tests (docs/ros2_control.md),
# its QoS (config/qos/ros2_control_sim.xml) built in.
set(ros2_sim_qos ${PROJECT_SOURCE_DIR}/config/qos/ros2_control_sim.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ros2_sim_qos})
file(READ ${ros2_sim_qos} TELEOP_SIM_QOS_XML)
configure_file(ros2_control_sim/qos.inc.in
               ${CMAKE_CURRENT_BINARY_DIR}/ros2_control_sim/ros2_control_sim_qos.inc @ONLY)
teleop_component(teleop-ros2-control-sim SOURCES ros2_control_sim/main.cpp
  LIBS teleop::idl_ros2_std teleop::core fastrtps)
target_include_directories(teleop-ros2-control-sim PRIVATE
                           ${CMAKE_CURRENT_BINARY_DIR}/ros2_control_sim)
# teleop-xr (docs/xr.md): Boost.Beast (Debian libboost-dev) for the page and its WebSocket,
# OpenSSL for HTTPS; the page's files built into the executable as the web view's are.
find_package(Boost 1.74 REQUIRED)
find_package(OpenSSL REQUIRED)
set(xr_embedded)
foreach(pair "index.html;xr_index_html" "xr.js;xr_page_js")
  list(GET pair 0 file)
  list(GET pair 1 function)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/xr_embedded_${function}.cpp)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/xr/web/${file} -DOUTPUT=${out}
            -DFUNCTION=${function} -P ${PROJECT_SOURCE_DIR}/common/webview/embed.cmake
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/xr/web/${file} ${PROJECT_SOURCE_DIR}/common/webview/embed.cmake
    COMMENT "Embedding xr/web/${file}")
  list(APPEND xr_embedded ${out})
endforeach()
teleop_component(teleop-xr SOURCES xr/main.cpp ${xr_embedded}
  LIBS teleop::dds teleop::config teleop::xr Boost::headers OpenSSL::SSL OpenSSL::Crypto
       nlohmann_json::nlohmann_json)

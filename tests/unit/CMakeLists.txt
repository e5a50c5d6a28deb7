# Unit tests, one folder per library under test, one executable per test file.

# core
teleop_test(unit_core_error SOURCES core/error_test.cpp LIBS teleop::core)
teleop_test(unit_core_demand SOURCES core/demand_test.cpp LIBS teleop::core)
teleop_test(unit_core_histogram SOURCES core/histogram_test.cpp LIBS teleop::core)
teleop_test(unit_core_log SOURCES core/log_test.cpp LIBS teleop::core)
teleop_test(unit_core_seq_window SOURCES core/seq_window_test.cpp LIBS teleop::core)
teleop_test(unit_core_shutdown SOURCES core/shutdown_test.cpp LIBS teleop::core)
teleop_test(unit_core_stats SOURCES core/stats_test.cpp LIBS teleop::core)
teleop_test(unit_core_time SOURCES core/time_test.cpp LIBS teleop::core)
teleop_test(unit_core_file SOURCES core/file_test.cpp LIBS teleop::core)
teleop_test(unit_core_format SOURCES core/format_test.cpp LIBS teleop::core)
teleop_test(unit_core_shutdown_early SOURCES core/shutdown_early_test.cpp LIBS teleop::core)

# app
teleop_test(unit_app_app SOURCES app/app_test.cpp LIBS teleop::app)
teleop_test(unit_app_field_options SOURCES app/field_options_test.cpp LIBS teleop::app)

# config
teleop_test(unit_config_config_node SOURCES config/config_node_test.cpp LIBS teleop::yaml)
teleop_test(unit_config_yaml SOURCES config/yaml_test.cpp LIBS teleop::yaml)
teleop_test(unit_config_field_table SOURCES config/field_table_test.cpp LIBS teleop::yaml)
teleop_test(unit_config_mapping_config SOURCES config/mapping_config_test.cpp
            LIBS teleop::config teleop::mapping)
target_compile_definitions(unit_config_mapping_config PRIVATE
                           TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
teleop_test(unit_config_bus_config SOURCES config/bus_config_test.cpp LIBS teleop::config)
teleop_test(unit_config_arm_config SOURCES config/arm_config_test.cpp LIBS teleop::config)
target_compile_definitions(unit_config_arm_config PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
teleop_test(unit_config_hand_profile SOURCES config/hand_profile_test.cpp LIBS teleop::config)
target_compile_definitions(unit_config_hand_profile PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# mapping
teleop_test(unit_mapping_joint_space SOURCES mapping/joint_space_test.cpp LIBS teleop::mapping)
teleop_test(unit_mapping_wrist SOURCES mapping/wrist_test.cpp LIBS teleop::mapping)
teleop_test(unit_mapping_relative_wrist SOURCES mapping/relative_wrist_test.cpp LIBS teleop::mapping)
teleop_test(unit_mapping_fuzzy SOURCES mapping/fuzzy_test.cpp LIBS teleop::mapping)
teleop_test(unit_mapping_pose SOURCES mapping/pose_test.cpp LIBS teleop::mapping)
teleop_test(unit_mapping_hybrid SOURCES mapping/hybrid_test.cpp LIBS teleop::mapping)

# can
teleop_test(unit_can_codec SOURCES can/codec_test.cpp LIBS teleop::can)
teleop_test(unit_can_udp_loopback_bus SOURCES can/udp_loopback_bus_test.cpp LIBS teleop::can)
teleop_test(unit_can_bus_config SOURCES can/bus_config_test.cpp LIBS teleop::can)

# hand
teleop_test(unit_hand_sah SOURCES hand/sah_test.cpp LIBS teleop::hand)
teleop_test(unit_hand_simulated_joints SOURCES hand/simulated_joints_test.cpp LIBS teleop::hand)

# hand_sim: the hand side of the CAN protocol, on an injected clock
teleop_test(unit_hand_sim SOURCES hand_sim/simulated_can_hand_test.cpp
            LIBS teleop::hand_sim teleop::config)
target_compile_definitions(unit_hand_sim PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# hand_server
teleop_test(unit_hand_server_can SOURCES hand_server/hand_controller_can_test.cpp
            LIBS teleop::hand_server)
teleop_test(unit_hand_server_controller SOURCES hand_server/hand_controller_test.cpp
            LIBS teleop::hand_server)
teleop_test(unit_hand_server_config SOURCES hand_server/hand_server_config_test.cpp
            LIBS teleop::hand_server teleop::config)
target_compile_definitions(unit_hand_server_config PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# hand_geometry
teleop_test(unit_hand_geometry SOURCES hand_geometry/hand_geometry_test.cpp LIBS teleop::hand_geometry)
teleop_test(unit_hand_geometry_grasp_poses SOURCES hand_geometry/grasp_pose_collision_test.cpp
            LIBS teleop::hand_geometry teleop::mapping)

# synthetic
teleop_test(unit_synthetic_glove SOURCES synthetic/synthetic_glove_test.cpp LIBS teleop::synthetic)
teleop_test(unit_synthetic_wrist SOURCES synthetic/synthetic_wrist_test.cpp LIBS teleop::synthetic)
teleop_test(unit_synthetic_wrist_replay SOURCES synthetic/wrist_replay_test.cpp LIBS teleop::synthetic)
teleop_test(unit_synthetic_recognition SOURCES synthetic/recognition_test.cpp
            LIBS teleop::synthetic teleop::mapping)

# dds
teleop_test(unit_dds_delay SOURCES dds/delay_test.cpp LIBS teleop::dds)
teleop_test(unit_dds_security SOURCES dds/security_test.cpp LIBS teleop::dds)
teleop_test(unit_dds_ownership SOURCES dds/ownership_test.cpp LIBS teleop::dds)
teleop_test(unit_dds_ros2_mode SOURCES dds/ros2_mode_test.cpp LIBS teleop::dds)

# csv
teleop_test(unit_csv_csv SOURCES csv/csv_test.cpp LIBS teleop::csv)

# session
teleop_test(unit_session_session SOURCES session/session_test.cpp LIBS teleop::session)
teleop_test(unit_session_mcap_session SOURCES session/mcap_session_test.cpp LIBS teleop::session teleop::mcap)

# mcap
teleop_test(unit_mcap_mcap SOURCES mcap/mcap_test.cpp LIBS teleop::mcap)

# pipeline
teleop_test(unit_pipeline_hand_pipeline SOURCES pipeline/hand_pipeline_test.cpp
            LIBS teleop::pipeline teleop::synthetic)

# calibration
teleop_test(unit_calibration_calibration SOURCES calibration/calibration_test.cpp
            LIBS teleop::calibration teleop::config teleop::synthetic teleop::gloves)

# learning
teleop_test(unit_learning_svm SOURCES learning/svm_test.cpp
            LIBS teleop::learning teleop::synthetic)
teleop_test(unit_learning_model_file SOURCES learning/model_file_test.cpp
            LIBS teleop::learning teleop::gesture)
target_compile_definitions(unit_learning_model_file PRIVATE
                           TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
teleop_test(unit_learning_regression_mlp SOURCES learning/regression_mlp_test.cpp
            LIBS teleop::learning)

# gesture
teleop_test(unit_gesture_mapping SOURCES gesture/gesture_test.cpp
            LIBS teleop::gesture teleop::config teleop::synthetic)
target_compile_definitions(unit_gesture_mapping PRIVATE
                           TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# kinematics
# Thousands of 1 kHz control steps each: well under a second optimised, but Eigen unoptimised
# under the sanitizers (Debug) is some hundred times slower, hence the longer timeouts.
teleop_test(unit_kinematics_arm_model SOURCES kinematics/arm_model_test.cpp LIBS teleop::kinematics)
teleop_test(unit_kinematics_ik SOURCES kinematics/ik_test.cpp LIBS teleop::kinematics TIMEOUT 240)
teleop_test(unit_kinematics_arm_controller SOURCES kinematics/arm_controller_test.cpp
            LIBS teleop::kinematics TIMEOUT 240)
teleop_test(unit_kinematics_closed_loop SOURCES kinematics/closed_loop_test.cpp
            LIBS teleop::kinematics teleop::mapping teleop::synthetic TIMEOUT 240)

# dataset
teleop_test(unit_dataset_dataset SOURCES dataset/dataset_test.cpp
            LIBS teleop::dataset teleop::session)

# collect
teleop_test(unit_collect_loop SOURCES collect/collect_loop_test.cpp LIBS teleop::collect)
teleop_test(unit_collect_collector SOURCES collect/collector_test.cpp
            LIBS teleop::collect teleop::synthetic)
teleop_test(unit_evaluation_evaluation SOURCES evaluation/evaluation_test.cpp
            LIBS teleop::evaluation teleop::dataset teleop::gesture)
teleop_test(unit_evaluation_paper1 SOURCES evaluation/paper1_test.cpp LIBS teleop::evaluation)
teleop_test(unit_evaluation_train_on_one SOURCES evaluation/train_on_one_test.cpp
            LIBS teleop::evaluation teleop::dataset teleop::gesture)
teleop_test(unit_synthetic_geometric_operator SOURCES synthetic/geometric_operator_test.cpp
            LIBS teleop::synthetic)

# waypoints
teleop_test(unit_config_waypoints_file SOURCES config/waypoints_file_test.cpp LIBS teleop::config)
teleop_test(unit_waypoints_editor SOURCES waypoints/editor_test.cpp LIBS teleop::waypoints)
teleop_test(unit_waypoints_terminal SOURCES waypoints/terminal_test.cpp LIBS teleop::waypoints util)

# gloves
teleop_test(unit_gloves_cyberglove SOURCES gloves/cyberglove_test.cpp LIBS teleop::gloves)
teleop_test(unit_gloves_udp_glove SOURCES gloves/udp_glove_test.cpp LIBS teleop::gloves)
teleop_test(unit_gloves_glove_model SOURCES gloves/glove_model_test.cpp LIBS teleop::gloves)

# wrist
teleop_test(unit_wrist_wrist_check SOURCES wrist/wrist_check_test.cpp LIBS teleop::wrist)

# deadman
teleop_test(unit_deadman_key_state SOURCES deadman/key_state_test.cpp LIBS teleop::deadman)
teleop_test(unit_deadman_evdev_switch SOURCES deadman/evdev_switch_test.cpp LIBS teleop::deadman)

# camera (paper 2's wrist tracker from a camera, docs/camera-tracker.md)
teleop_test(unit_camera_band_tracker SOURCES camera/band_tracker_test.cpp LIBS teleop::camera)
teleop_test(unit_camera_config SOURCES camera/camera_config_test.cpp LIBS teleop::camera)
target_compile_definitions(unit_camera_config PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
teleop_test(unit_camera_frame_source SOURCES camera/frame_source_test.cpp
            LIBS teleop::camera teleop_opencv_videoio)  # it writes videos to read
# webview
teleop_test(unit_webview_web_server SOURCES webview/web_server_test.cpp LIBS teleop::webview
            TIMEOUT 60)
teleop_test(unit_webview_live SOURCES webview/live_test.cpp
            LIBS teleop::webview teleop::config nlohmann_json::nlohmann_json)
target_compile_definitions(unit_webview_live PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ros2 (docs/ros2.md)
teleop_test(unit_ros2_convert SOURCES ros2/convert_test.cpp LIBS teleop::ros2)
target_compile_definitions(unit_ros2_convert PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# dynamixel
teleop_test(unit_dynamixel_protocol SOURCES dynamixel/protocol_test.cpp LIBS teleop::dynamixel)
teleop_test(unit_dynamixel_hand SOURCES dynamixel/dynamixel_hand_test.cpp LIBS teleop::dynamixel)
teleop_test(unit_dynamixel_config SOURCES dynamixel/dynamixel_config_test.cpp
            LIBS teleop::dynamixel teleop::config yaml-cpp)
target_compile_definitions(unit_dynamixel_config PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ros2_control (the backends' decisions and config; the DDS side: tests/ros2_control)
teleop_test(unit_ros2_control_core SOURCES ros2_control/core_test.cpp LIBS teleop::ros2_control)
teleop_test(unit_ros2_control_config SOURCES ros2_control/config_test.cpp LIBS teleop::ros2_control)

# hand_backends (the profile's hardware: section -> the hand server's backend)
teleop_test(unit_hand_backends SOURCES hand_backends/hand_backends_test.cpp
            LIBS teleop::hand_backends teleop::config)
target_compile_definitions(unit_hand_backends PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# arm (the arm server's controller, its SIMULATED joints and its hardware section)
teleop_test(unit_arm_core SOURCES arm/core_test.cpp LIBS teleop::arm)
teleop_test(unit_arm_hardware_config SOURCES arm/hardware_config_test.cpp LIBS teleop::arm)
target_compile_definitions(unit_arm_hardware_config PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# xr (the headset as glove and tracker, docs/xr.md)
teleop_test(unit_xr_hand_angles SOURCES xr/hand_angles_test.cpp LIBS teleop::xr)
teleop_test(unit_xr_frame SOURCES xr/frame_test.cpp LIBS teleop::xr)
teleop_test(unit_xr_client_gate SOURCES xr/client_gate_test.cpp LIBS teleop::xr)
teleop_test(unit_xr_operator_state SOURCES xr/operator_state_test.cpp LIBS teleop::xr)
teleop_test(unit_xr_clock SOURCES xr/xr_clock_test.cpp LIBS teleop::xr)
# monitoring (teleop-monitor's statistics, trace and summary, docs/webview.md)
teleop_test(unit_monitoring_stats SOURCES monitoring/stats_test.cpp LIBS teleop::monitoring)
teleop_test(unit_monitoring_trace SOURCES monitoring/trace_test.cpp LIBS teleop::monitoring)
teleop_test(unit_monitoring_summary SOURCES monitoring/summary_test.cpp LIBS teleop::monitoring)

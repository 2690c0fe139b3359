find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per src/ folder (tests mirror src/); closed-loop tests carry the label "closed_loop".
function(stylewalk_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE STYLEWALK_BINARY="$<TARGET_FILE:stylewalk>"
                                             STYLEWALK_ROOT_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABEL}")
endfunction()

pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
stylewalk_test(test_math SOURCES math/test_qp.cpp math/test_spline.cpp math/test_sparse_ldlt.cpp math/IpoptQp.cpp
  LIBS stylewalk_math stylewalk_kkt PkgConfig::IPOPT LABEL unit)
stylewalk_test(test_control SOURCES control/test_plan.cpp control/test_contact_gate.cpp control/test_swing_foot.cpp control/test_com_zmp.cpp control/test_ik.cpp control/test_trajectory_controller.cpp
  LIBS stylewalk_control LABEL unit)
stylewalk_test(test_adjustment SOURCES adjustment/test_centroidal_mpc.cpp adjustment/test_step_timing.cpp LIBS stylewalk_adjustment stylewalk_generation
  LABEL unit)
stylewalk_test(test_generation SOURCES generation/test_simple_planner.cpp LIBS stylewalk_generation LABEL unit)
# MANN: the Eigen inference checked against libtorch, and training (links stylewalk_learn, i.e. libtorch)
stylewalk_test(test_mann SOURCES generation/test_mann.cpp generation/test_mann_schedule.cpp LIBS stylewalk_learn LABEL unit)
stylewalk_test(test_learn SOURCES learn/test_training.cpp LIBS stylewalk_learn LABEL unit)
stylewalk_test(test_train_cli SOURCES learn/test_train_cli.cpp LIBS stylewalk_generation LABEL cli)
add_dependencies(test_train_cli stylewalk)
stylewalk_test(test_io SOURCES io/test_config.cpp io/test_dataset.cpp io/test_files.cpp io/test_plot.cpp io/test_worker.cpp LIBS stylewalk_io LABEL unit)
stylewalk_test(test_robot SOURCES robot/test_model.cpp robot/test_robot_model.cpp LIBS stylewalk_robot LABEL unit)
stylewalk_test(test_sim SOURCES sim/test_push.cpp sim/test_plant.cpp sim/test_renderer.cpp LIBS stylewalk_sim LABEL unit)
stylewalk_test(test_walking SOURCES walking/test_stand.cpp walking/test_walk.cpp walking/test_walk_mann.cpp
  walking/test_push.cpp LIBS stylewalk_walking LABEL closed_loop)
stylewalk_test(test_walking_parts SOURCES walking/test_mann_nominal.cpp walking/test_play_input.cpp LIBS stylewalk_walking LABEL unit)
# the NMPC's thread and a paced run (--realtime), which asserts the threads' bookkeeping, not the walk (it depends
# on the machine's speed); docs/design/experiments.md: run once under ThreadSanitizer
stylewalk_test(test_walking_threads SOURCES walking/test_async_adjustment.cpp LIBS stylewalk_walking LABEL threads)
stylewalk_test(test_estimation SOURCES estimation/test_momentum_observer.cpp estimation/test_external_wrench.cpp estimation/test_kalman.cpp LIBS stylewalk_estimation LABEL unit)
stylewalk_test(test_cli SOURCES apps/test_cli.cpp LIBS nlohmann_json::nlohmann_json LABEL cli)
add_dependencies(test_cli stylewalk)
# `stylewalk view` under Xvfb (xvfb-run, Mesa llvmpipe)
stylewalk_test(test_view SOURCES sim/test_viewer.cpp LIBS stylewalk_io LABEL cli)
add_dependencies(test_view stylewalk)
# `stylewalk play` under Xvfb, scripted input in lockstep
stylewalk_test(test_play SOURCES apps/test_play.cpp LIBS stylewalk_io nlohmann_json::nlohmann_json LABEL cli)
add_dependencies(test_play stylewalk)
# config/default.toml against the code's defaults, through the CLI's list of every block's keys
stylewalk_test(test_config_keys SOURCES apps/test_config_keys.cpp ${PROJECT_SOURCE_DIR}/apps/config_keys.cpp
  LIBS stylewalk_walking stylewalk_learn stylewalk_mocap stylewalk_tuning LABEL unit)
stylewalk_test(test_mocap SOURCES mocap/test_bvh.cpp mocap/test_retarget.cpp mocap/test_features.cpp LIBS stylewalk_mocap LABEL unit)
stylewalk_test(test_style SOURCES style/test_gait_features.cpp style/test_style_classifier.cpp LIBS stylewalk_style LABEL unit)
stylewalk_test(test_style_eval_cli SOURCES apps/test_style_eval.cpp LIBS nlohmann_json::nlohmann_json LABEL cli)
add_dependencies(test_style_eval_cli stylewalk)
stylewalk_test(test_mocap_cli SOURCES mocap/test_mocap_cli.cpp LIBS stylewalk_io LABEL cli)
add_dependencies(test_mocap_cli stylewalk)
# MANN autoregression, joystick, C1-C3 (random-weight model of the generation's layout; no libtorch)
stylewalk_test(test_mann_generation SOURCES generation/test_joystick.cpp generation/test_mann_generator.cpp
  generation/test_command_tracking.cpp
  LIBS stylewalk_generation LABEL unit)
stylewalk_test(test_generate_cli SOURCES generation/test_generate_cli.cpp LIBS stylewalk_generation LABEL cli)
add_dependencies(test_generate_cli stylewalk)
stylewalk_test(test_mocap_folder SOURCES mocap/test_mocap_folder.cpp LIBS stylewalk_io LABEL long)
add_dependencies(test_mocap_folder stylewalk)
# the shipped model's must-show (models/mann/default.mann, through the CLI)
stylewalk_test(test_mann_default SOURCES generation/test_mann_default.cpp LIBS stylewalk_robot stylewalk_io LABEL cli)
add_dependencies(test_mann_default stylewalk)
# KF tuning: the paper's GA (pagmo UDA), the objective, tune-kf / record-joints through the CLI
stylewalk_test(test_tuning SOURCES tuning/test_tuning.cpp LIBS stylewalk_tuning LABEL unit)
add_dependencies(test_tuning stylewalk)

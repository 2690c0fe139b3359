add_library(stylewalk_math math/QpSolver.cpp math/Spline.cpp)
target_include_directories(stylewalk_math PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stylewalk_math PUBLIC Eigen3::Eigen)

# One library per layer; arrows point down the stack only (see README "Layout").
add_library(stylewalk_io
  io/Config.cpp io/Dataset.cpp io/Files.cpp io/Image.cpp io/Plot.cpp io/TickLog.cpp io/Timing.cpp io/Worker.cpp)
target_include_directories(stylewalk_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stylewalk_io PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)

add_library(stylewalk_robot robot/RobotModel.cpp robot/MujocoModel.cpp robot/Posture.cpp)
target_include_directories(stylewalk_robot PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(stylewalk_robot PUBLIC STYLEWALK_ROOT="${PROJECT_SOURCE_DIR}")
target_link_libraries(stylewalk_robot PUBLIC Eigen3::Eigen mujoco::mujoco)

add_library(stylewalk_sim sim/Plant.cpp sim/Push.cpp sim/LogPlayback.cpp sim/Renderer.cpp)
target_link_libraries(stylewalk_sim PUBLIC stylewalk_robot stylewalk_io PRIVATE PkgConfig::OSMESA)
# the window of `stylewalk view` (GLFW: only the app links it)
add_library(stylewalk_view sim/Viewer.cpp)
target_link_libraries(stylewalk_view PUBLIC stylewalk_sim PRIVATE glfw)

add_library(stylewalk_control control/Plan.cpp control/SwingFootPlanner.cpp control/ComZmpController.cpp
  control/QpInverseKinematics.cpp control/TrajectoryController.cpp control/FootAdmittance.cpp
  control/ContactGate.cpp)
target_link_libraries(stylewalk_control PUBLIC stylewalk_robot stylewalk_math stylewalk_io)

add_library(stylewalk_estimation estimation/LeggedOdometry.cpp estimation/MomentumObserver.cpp estimation/ExternalWrench.cpp
  estimation/JointKalmanFilter.cpp)
target_link_libraries(stylewalk_estimation PUBLIC stylewalk_robot stylewalk_math stylewalk_io)

find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# Our KKT solver for Ipopt (adjustment/KktLinearSolver.hpp): a shared library, because Ipopt's HSL loader finds
# the MA27 entry points in one (it is loaded with the program, and the loader is pointed at it).
add_library(stylewalk_kkt SHARED adjustment/KktLinearSolver.cpp math/SparseLdlt.cpp)
target_include_directories(stylewalk_kkt PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stylewalk_kkt PUBLIC Eigen3::Eigen PRIVATE PkgConfig::IPOPT ${CMAKE_DL_LIBS})
add_library(stylewalk_adjustment adjustment/CentroidalMpc.cpp adjustment/StepTiming.cpp)
target_link_libraries(stylewalk_adjustment PUBLIC stylewalk_control
  PRIVATE stylewalk_kkt PkgConfig::IPOPT ${CMAKE_DL_LIBS})

add_library(stylewalk_generation generation/SimplePlanner.cpp generation/Mann.cpp generation/MannSchedule.cpp
  generation/MannFeatures.cpp generation/Joystick.cpp generation/Autoregression.cpp generation/MannGenerator.cpp
  generation/CommandTracking.cpp)
target_link_libraries(stylewalk_generation PUBLIC stylewalk_control)

# MANN training: the only library that links libtorch (keep it out of every other target: it compiles slowly).
add_library(stylewalk_learn learn/Training.cpp)
target_link_libraries(stylewalk_learn PUBLIC stylewalk_generation stylewalk_io PRIVATE ${TORCH_LIBRARIES})

add_library(stylewalk_walking walking/Runner.cpp walking/Walking.cpp walking/MannNominal.cpp walking/AsyncAdjustment.cpp walking/Adjustment.cpp
  walking/Report.cpp walking/PlayInput.cpp)
target_link_libraries(stylewalk_walking PUBLIC stylewalk_sim stylewalk_io stylewalk_control stylewalk_estimation
  stylewalk_generation stylewalk_adjustment)

# KF tuning (GA, pagmo): the only library that links pagmo, kept out of the controller.
find_package(Pagmo REQUIRED)
add_library(stylewalk_tuning tuning/KalmanObjective.cpp tuning/JointDataset.cpp tuning/PaperGa.cpp tuning/KalmanTuning.cpp)
target_link_libraries(stylewalk_tuning PUBLIC stylewalk_estimation stylewalk_io Pagmo::pagmo)

add_library(stylewalk_mocap mocap/Bvh.cpp mocap/SkeletonMap.cpp mocap/Retargeter.cpp mocap/Motion.cpp
  mocap/Features.cpp mocap/DatasetBuilder.cpp mocap/CommandReference.cpp)
target_link_libraries(stylewalk_mocap PUBLIC stylewalk_robot stylewalk_math stylewalk_io)

# Style fidelity (`stylewalk style-eval`): gait features of any robot motion and the style classifier.
add_library(stylewalk_style style/GaitFeatures.cpp style/StyleClassifier.cpp)
target_link_libraries(stylewalk_style PUBLIC stylewalk_mocap nlohmann_json::nlohmann_json)

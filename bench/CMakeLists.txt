find_package(benchmark REQUIRED)
add_executable(bench_robot bench_robot.cpp)
target_link_libraries(bench_robot PRIVATE stylewalk_sim benchmark::benchmark)

pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
add_executable(bench_control bench_control.cpp ../tests/math/IpoptQp.cpp)
target_link_libraries(bench_control PRIVATE stylewalk_walking PkgConfig::IPOPT benchmark::benchmark)

add_executable(bench_adjustment bench_adjustment.cpp)
target_link_libraries(bench_adjustment PRIVATE stylewalk_adjustment stylewalk_generation)

add_executable(bench_generation bench_generation.cpp)
target_link_libraries(bench_generation PRIVATE stylewalk_generation)

add_executable(bench_learn bench_learn.cpp)
target_link_libraries(bench_learn PRIVATE stylewalk_learn)

add_executable(bench_mocap bench_mocap.cpp)
target_link_libraries(bench_mocap PRIVATE stylewalk_mocap)

add_executable(bench_push_recovery bench_push_recovery.cpp)
target_link_libraries(bench_push_recovery PRIVATE stylewalk_walking)

add_executable(bench_estimation bench_estimation.cpp)
target_link_libraries(bench_estimation PRIVATE stylewalk_tuning)

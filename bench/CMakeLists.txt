find_package(benchmark REQUIRED)
add_executable(bench_robot bench_robot.cpp)
target_link_libraries(bench_robot PRIVATE stylewalk_sim benchmark::benchmark)

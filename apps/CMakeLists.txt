add_executable(stylewalk stylewalk.cpp learn_commands.cpp generate_commands.cpp mocap_commands.cpp)
target_link_libraries(stylewalk PRIVATE stylewalk_walking stylewalk_learn stylewalk_mocap CLI11::CLI11)

add_executable(stylewalk stylewalk.cpp learn_commands.cpp)
target_link_libraries(stylewalk PRIVATE stylewalk_walking stylewalk_learn CLI11::CLI11)

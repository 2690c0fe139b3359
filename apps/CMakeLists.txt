add_executable(stylewalk stylewalk.cpp config_keys.cpp learn_commands.cpp generate_commands.cpp mocap_commands.cpp estimation_commands.cpp sweep_commands.cpp)
target_compile_definitions(stylewalk PRIVATE STYLEWALK_VERSION="${PROJECT_VERSION}")
target_link_libraries(stylewalk PRIVATE stylewalk_walking stylewalk_learn stylewalk_mocap stylewalk_tuning CLI11::CLI11)

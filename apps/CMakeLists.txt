add_executable(stylewalk stylewalk.cpp)
target_link_libraries(stylewalk PRIVATE stylewalk_walking CLI11::CLI11)

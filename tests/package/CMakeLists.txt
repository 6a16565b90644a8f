# A consumer of the installed package: proves find_package(tablenav) and the nav:: targets work.
cmake_minimum_required(VERSION 3.25)
project(tablenav_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(tablenav REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE nav::map_offline)

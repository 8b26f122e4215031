# A program outside the maglev tree that uses the installed package (tests/package/consumer_test.sh).
cmake_minimum_required(VERSION 3.25)
project(maglev_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(maglev 0.1 REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE maglev::core maglev::identify maglev::design maglev::reports)

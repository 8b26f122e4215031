# A program outside the maglev tree that uses the installed package (tests/package/consumer_test.sh).
cmake_minimum_required(VERSION 3.25)
project(maglev_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(maglev 0.1 REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE maglev::core maglev::identify maglev::design maglev::reports)
# Every installed header compiles alone (consumer_test.sh writes one file per header that
# includes only it, as <maglev/...>).
if(MAGLEV_HEADER_TUS)
  add_library(each_header_alone OBJECT ${MAGLEV_HEADER_TUS})
  target_link_libraries(each_header_alone PRIVATE maglev::core maglev::identify maglev::design maglev::reports)
  # Only whether each compiles: no object code (make does not ask for the .o of an OBJECT library).
  target_compile_options(each_header_alone PRIVATE -fsyntax-only)
endif()

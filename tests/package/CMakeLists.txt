# A program outside sealdec's tree that uses the installed package, as a user's would:
# configured and built by the test "package: ..." (tests/CMakeLists.txt) against a
# temporary install prefix.
cmake_minimum_required(VERSION 3.20)
project(sealdec_package_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(sealdec 0.1 REQUIRED)
foreach(target sealdec::core sealdec::io sealdec::parallel sealdec::sealdec)
  if(NOT TARGET ${target})
    message(FATAL_ERROR "find_package(sealdec) did not define ${target}")
  endif()
endforeach()

add_executable(package_example main.cpp)
target_link_libraries(package_example PRIVATE sealdec::sealdec)

# A program outside cylacc that reads archives through the installed package.
cmake_minimum_required(VERSION 3.25)
project(count_sections LANGUAGES CXX)
find_package(cylacc 0.1 CONFIG REQUIRED)
add_executable(count_sections count_sections.cpp)
target_link_libraries(count_sections PRIVATE cylacc::format)

# A project that uses an installed setloc: find_package(setloc CONFIG) and
# link setloc::setloc. tests/package configures and builds it against an
# install tree.
cmake_minimum_required(VERSION 3.25)
project(setloc_consumer LANGUAGES CXX)

find_package(setloc 0.1 CONFIG REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE setloc::setloc)
target_compile_definitions(consumer PRIVATE SETLOC_PACKAGE_VERSION="${setloc_VERSION}")

add_executable(locate_example locate_main.cpp)
target_link_libraries(locate_example PRIVATE setloc::setloc)

add_executable(handoff_example handoff_main.cpp)
target_link_libraries(handoff_example PRIVATE setloc::setloc)

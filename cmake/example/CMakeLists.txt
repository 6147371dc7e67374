# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
#
# A C++ program built against an installed dltcal through its CMake package
# (tests/check_cmake.sh builds it; it is also the example for users):
#   cmake -S cmake/example -B build/example -DCMAKE_PREFIX_PATH=/usr/local
# DLTCAL_WANT sets the version asked for (the test asks for others too).
cmake_minimum_required(VERSION 3.13)
project(dltcal_example LANGUAGES CXX)

if(NOT DEFINED DLTCAL_WANT)
  set(DLTCAL_WANT 0.3)
endif()
find_package(dltcal ${DLTCAL_WANT} REQUIRED COMPONENTS workflow)
message(STATUS "dltcal ${dltcal_VERSION} headers in ${dltcal_INCLUDE_DIRS}")

add_executable(dltcal_example main.cpp)
target_link_libraries(dltcal_example PRIVATE dltcal::workflow dltcal::dltcal)

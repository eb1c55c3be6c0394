# A C program built against an installed mavuq as its users build theirs:
#   cmake -S tests/install -B app-build -DCMAKE_PREFIX_PATH=<prefix>
# (test_install.sh does, and through pkg-config too). The lines of the
# README's example are lines of this file.
cmake_minimum_required(VERSION 3.18)
project(mavuq_app LANGUAGES C)

add_executable(app app.c)
find_package(mavuq 0.1 REQUIRED)
target_link_libraries(app PRIVATE mavuq::mavuq)
target_link_libraries(app PRIVATE m)

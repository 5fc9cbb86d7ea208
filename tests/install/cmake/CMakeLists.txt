# An integrator's CMake project on an installed vvs (tests/install/test_install.sh):
#   cmake -S tests/install/cmake -B build -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.13)
project(vvs_consumer C)
set(VVS_WANT 0.1 CACHE STRING "the vvs version asked for")
find_package(vvs ${VVS_WANT} REQUIRED)

add_executable(consumer ../consumer.c)
target_link_libraries(consumer PRIVATE vvs::host)
add_executable(consumer_ports ../ports.c)
target_link_libraries(consumer_ports PRIVATE vvs::ports)
set_target_properties(consumer consumer_ports PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_compile_options(consumer PRIVATE -Wall -Wextra -Werror)
target_compile_options(consumer_ports PRIVATE -Wall -Wextra -Werror)
message(STATUS "vvs ${vvs_VERSION}, ${vvs_REAL} reals")

# A program outside Cairn's tree that uses an installed Cairn: find_package(Cairn) gives the typed
# DDS client (Cairn::client) and a test helper that starts the installed cairnd (Cairn::testing).
#   cmake -S examples/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=<prefix> && cmake --build /tmp/consumer
#   /tmp/consumer/consumer        # exit 0: both answers checked
cmake_minimum_required(VERSION 3.22)
project(cairn_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Cairn 0.1 REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE Cairn::client Cairn::testing)

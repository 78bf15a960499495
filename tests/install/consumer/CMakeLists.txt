# A project that knows cfmpc only as an installed package, and uses only the controller:
# cfmpc::cfmpc, without the scenario component (no yaml-cpp on its include or link line).
cmake_minimum_required(VERSION 3.16)
project(cfmpc_consumer LANGUAGES CXX)

find_package(cfmpc 0.1 CONFIG REQUIRED)

add_executable(app main.cpp)
target_link_libraries(app PRIVATE cfmpc::cfmpc)
target_compile_definitions(app PRIVATE CFMPC_MODEL_DIR="${cfmpc_MODEL_DIR}")

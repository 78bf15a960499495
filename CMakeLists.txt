cmake_minimum_required(VERSION 3.16)
project(cfmpc VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Contact-feedback model predictive control for torque-controlled arms")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CFMPC_BUILD_TESTS "Build the tests" ON)
option(CFMPC_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(CFMPC_BUILD_EXAMPLES "Build the examples" ON)
option(CFMPC_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (Clang only)" OFF)
# CFMPC_SANITIZE: empty, or a -fsanitize= list such as "address,undefined" or "thread". It applies to
# everything built here (library, tests, examples, benchmarks); timings of such a build mean nothing.
# Debug information is the build type's choice (-g doubles an instrumented compile here).
set(CFMPC_SANITIZE "" CACHE STRING "Sanitizers to build with (-fsanitize=<list>), e.g. address,undefined or thread")
if(CFMPC_SANITIZE)
  add_compile_options(-fsanitize=${CFMPC_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${CFMPC_SANITIZE})
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)  # RealTimeRunner's MPC thread

add_library(cfmpc
  src/model.cpp
  src/urdf.cpp
  src/scenario.cpp
  src/scenario_runner.cpp
  src/real_time_runner.cpp
)
add_library(cfmpc::cfmpc ALIAS cfmpc)
target_include_directories(cfmpc PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(cfmpc PUBLIC cxx_std_17)
target_link_libraries(cfmpc PUBLIC Eigen3::Eigen Threads::Threads PRIVATE urdfdom::urdfdom_model ${console_bridge_LIBRARIES} yaml-cpp)
target_compile_options(cfmpc PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
set_target_properties(cfmpc PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

# The robot models ship with the package; CFMPC_MODEL_DIR lets examples find them in the build tree.
set(CFMPC_SOURCE_MODEL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/models)
# Scenario files name their URDF relative to themselves or to one of these model directories.
target_compile_definitions(cfmpc PRIVATE
  CFMPC_SOURCE_MODEL_DIR="${CFMPC_SOURCE_MODEL_DIR}"
  CFMPC_INSTALLED_MODEL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/cfmpc/models")

# The scenario runner (paper §IV): cfmpc_scenario FILE [--no-contact-feedback] [--out DIR] [--set KEY=VALUE]...
add_executable(cfmpc_scenario src/tools/cfmpc_scenario.cpp)
target_link_libraries(cfmpc_scenario PRIVATE cfmpc::cfmpc)
target_compile_options(cfmpc_scenario PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)

install(TARGETS cfmpc_scenario RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS cfmpc EXPORT cfmpcTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/cfmpc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cfmpc/models)
install(EXPORT cfmpcTargets NAMESPACE cfmpc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cfmpc)
configure_package_config_file(cmake/cfmpcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/cfmpcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cfmpc
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cfmpcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cfmpcConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/cfmpcConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cfmpc)

if(CFMPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CFMPC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(CFMPC_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
# Always: it builds the libFuzzer binaries with CFMPC_BUILD_FUZZERS and the replay tests with CFMPC_BUILD_TESTS.
add_subdirectory(fuzz)

cmake_minimum_required(VERSION 3.18)
project(granular_layer LANGUAGES CXX)

# Release by default: Debian's Debug deal.II library is 15 to 70 times slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(GRANULAR_WITH_DEALII "Build the deal.II finite-element solver and what needs it" ON)
option(GRANULAR_SANITIZE "Build with AddressSanitizer and UBSan (forces GRANULAR_WITH_DEALII off)" OFF)
if(GRANULAR_SANITIZE)
  set(GRANULAR_WITH_DEALII OFF CACHE BOOL "" FORCE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -g0)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# Open MPI's process-lifetime allocations drown LeakSanitizer's reports: the
# sanitizer build leaves MPI out (the MPI paths are tested in the Release build).
if(NOT GRANULAR_SANITIZE)
  find_package(MPI COMPONENTS CXX)
endif()
find_package(NLopt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # orthofit's JSON result, and the test that reads it back
find_package(GTest REQUIRED)
if(GRANULAR_WITH_DEALII)
  find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
endif()

# Python with matplotlib draws the PNG figures (Debian's python3-matplotlib).
find_program(GRANULAR_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(GRANULAR_PLOT_SCRIPT_DIR "${CMAKE_CURRENT_SOURCE_DIR}/fit/scripts")

enable_testing()
add_subdirectory(fem)
add_subdirectory(dem)
add_subdirectory(fit)
add_subdirectory(tests)

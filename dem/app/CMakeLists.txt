# dem_app: the dem-layer subcommands, one source file each (src/), and their
# shared option groups (options.hpp); dem-layer is main.cpp's dispatcher.
add_library(dem_app
  src/options.cpp
  src/prepare.cpp
  src/respond.cpp
  src/ensemble.cpp
  src/critical.cpp
  src/vtu.cpp
  src/micro.cpp
  src/modes.cpp
  src/fields.cpp
  src/decompose.cpp
  src/jackknife.cpp)
target_include_directories(dem_app PUBLIC include)
target_link_libraries(dem_app PUBLIC dem_response dem_analysis dem_core granular_io)

add_executable(dem-layer main.cpp)
target_link_libraries(dem-layer PRIVATE dem_app)

# dem_core: engine, contact law, snapshots, VTU, preparation (deposition protocols in src/protocols/, flow rules).
add_library(dem_core
  src/contact_law.cpp
  src/contact_forces.cpp
  src/snapshot.cpp
  src/neighbor_list.cpp
  src/engine.cpp
  src/active_set.cpp
  src/preparation.cpp
  src/deposition.cpp
  src/protocols/grain_by_grain.cpp
  src/protocols/strict_grain_by_grain.cpp
  src/protocols/showers.cpp
  src/protocols/rain.cpp
  src/vtu.cpp)
target_include_directories(dem_core PUBLIC include PRIVATE src)
target_link_libraries(dem_core PUBLIC granular_io Eigen3::Eigen)
# sqrt without errno handling: the inner contact loop inlines it (no NaN or
# result changes; sqrt is never given a negative argument there).
target_compile_options(dem_core PRIVATE -fno-math-errno)

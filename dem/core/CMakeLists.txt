# dem_core: engine, contact law, snapshots, VTU, preparation (GG, RL).
add_library(dem_core
  src/contact_forces.cpp
  src/snapshot.cpp
  src/neighbor_list.cpp
  src/engine.cpp
  src/preparation.cpp
  src/vtu.cpp)
target_include_directories(dem_core PUBLIC include)
target_link_libraries(dem_core PUBLIC granular_io Eigen3::Eigen)

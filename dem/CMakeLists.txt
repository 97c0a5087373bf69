# dem_core:     engine, contact law, packing snapshots, preparation (GG, RL).
# dem_analysis: stiffness matrix, linear response, microstructure, modes.
# dem_response: overload response (MD and linear), coarse graining, ensembles.
# None depends on anything heavier than Eigen (Spectra/LAPACK for the modes).
add_subdirectory(core)
add_subdirectory(analysis)
add_subdirectory(response)
add_subdirectory(app)
add_subdirectory(bench)

include(GoogleTest)

# One test executable per part; deal.II-free tests also run under the
# sanitizer build (GRANULAR_SANITIZE).
add_subdirectory(io)
add_subdirectory(fem)
add_subdirectory(dem)
add_subdirectory(fit)
add_subdirectory(study)

add_subdirectory(engine)
add_subdirectory(vehicles)
add_subdirectory(scenarios)

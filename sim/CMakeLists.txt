# The plant side: reference integrations of the papers' scenarios (and later the SIL plant).
add_subdirectory(reference)
# SIL plant library and the sim program.
add_subdirectory(plant)
add_subdirectory(app)
add_subdirectory(reconfig_reference)
add_subdirectory(bench)

# Flight software: the GNC library (pure math), and later the executive and I/O adapters.
add_subdirectory(gnc)
# SIL: interface definitions (DBC, LCM types), I/O adapters, executive and the fsw program.
add_subdirectory(interfaces)
add_subdirectory(config)
add_subdirectory(io)
add_subdirectory(executive)
add_subdirectory(app)
add_subdirectory(security)
add_subdirectory(interfaces/dds)
add_subdirectory(io/dds)

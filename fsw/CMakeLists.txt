# Flight software: the GNC library (pure math), and later the executive and I/O adapters.
add_subdirectory(gnc)

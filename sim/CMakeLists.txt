# The plant side: reference integrations of the papers' scenarios (and later the SIL plant).
add_subdirectory(reference)

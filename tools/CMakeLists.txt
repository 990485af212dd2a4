add_subdirectory(ambidex)

add_subdirectory(generic)
add_subdirectory(ai)

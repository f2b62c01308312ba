add_subdirectory(drag)

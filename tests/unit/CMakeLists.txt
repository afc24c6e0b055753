pebblepack_add_test(test_core SOURCES test_random.cpp test_periodic_box.cpp test_size_distribution.cpp)
pebblepack_add_test(test_grid SOURCES test_cell_grid.cpp)
pebblepack_add_test(test_packing SOURCES test_indexed_heap.cpp test_jodrey_tory_step.cpp
                    test_overlap_check.cpp test_reference_grid.cpp)
# The engine's internal reference grid is tested directly.
target_include_directories(test_packing PRIVATE ${PROJECT_SOURCE_DIR}/src)
add_subdirectory(io)

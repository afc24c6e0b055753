# The DEM hand-off in LIGGGHTS and LAMMPS (skipped when they are not installed).
pebblepack_add_test(test_dem SOURCES test_dem_load.cpp LIBS pebblepack_io)

pebblepack_add_test(test_io
  SOURCES test_config.cpp test_diameters_file.cpp test_packing_csv.cpp test_summary_json.cpp
          test_atomic_file.cpp test_stl_reader.cpp test_sieve_table.cpp test_analysis_config.cpp
          test_analysis_output.cpp
  LIBS pebblepack_io GTest::gmock)

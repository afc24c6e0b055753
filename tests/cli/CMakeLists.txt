pebblepack_add_test(test_cli SOURCES test_cli.cpp test_cli_analysis.cpp LIBS pebblepack_io GTest::gmock)
add_dependencies(test_cli pebblepack_cli)
pebblepack_add_test(test_cli_convert SOURCES test_cli_convert.cpp LIBS pebblepack_io GTest::gmock)
add_dependencies(test_cli_convert pebblepack_cli)

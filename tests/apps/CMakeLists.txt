# The command line, run as a user would. Each test checks the exit status or the output.
set(paper_loops ${PROJECT_SOURCE_DIR}/experiments/paper/loops.toml)
set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)

add_test(NAME cli.version COMMAND ncsmac --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "${PROJECT_VERSION}")

add_test(NAME cli.inspect_paper_text COMMAND ncsmac inspect ${paper_loops})
set_tests_properties(cli.inspect_paper_text PROPERTIES PASS_REGULAR_EXPRESSION
  "loop class pendulum \\(4x1\\).*loop class pendulum_physical \\(4x1\\)")

# The JSON output checked independently by numpy (DARE residual, gain, spectral radii, MSE).
add_test(NAME cli.inspect_paper_json_checked_by_numpy
  COMMAND sh -c "$<TARGET_FILE:ncsmac> inspect ${paper_loops} --json --max-age 30 | /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_inspect_json.py 5")

add_test(NAME cli.inspect_unknown_key_names_file_and_key COMMAND ncsmac inspect ${data}/unknown_key.toml)
set_tests_properties(cli.inspect_unknown_key_names_file_and_key PROPERTIES PASS_REGULAR_EXPRESSION
  "unknown_key.toml: loop_class.easy.sgima: unknown key; allowed here: builtin, A, B, sigma")

add_test(NAME cli.inspect_unstabilisable_is_a_clear_error COMMAND ncsmac inspect ${data}/unstabilisable.toml)
set_tests_properties(cli.inspect_unstabilisable_is_a_clear_error PROPERTIES PASS_REGULAR_EXPRESSION
  "unstabilisable.toml: loop_class.stuck: .*not stabilisable")

add_test(NAME cli.inspect_missing_file COMMAND ncsmac inspect ${data}/does_not_exist.toml)
set_tests_properties(cli.inspect_missing_file PROPERTIES WILL_FAIL TRUE)

add_test(NAME cli.no_subcommand_is_an_error COMMAND ncsmac)
set_tests_properties(cli.no_subcommand_is_an_error PROPERTIES WILL_FAIL TRUE)

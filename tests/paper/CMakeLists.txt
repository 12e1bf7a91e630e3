ncsmac_add_test_program(paper_tests TEST_PREFIX "paper." paper_orderings_test.cpp)

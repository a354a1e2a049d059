pack_add_test(test_theory SOURCES test_theory.cpp LIBS pack_theory)

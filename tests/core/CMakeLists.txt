pack_add_test(test_core SOURCES test_box.cpp test_snapshot.cpp test_atomic_file.cpp test_region.cpp
  test_helpers.cpp test_exact_sum.cpp test_spin_barrier.cpp LIBS pack_core)

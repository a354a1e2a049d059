pack_add_test(test_fits
  SOURCES test_dataset.cpp test_nist.cpp test_recovery.cpp test_degenerate.cpp
          test_driver.cpp
  LIBS pack_fits)
# 100 seeded noisy trials per fit: seconds, not minutes, so part of the unit suite.
pack_add_test(test_fits_coverage SOURCES test_coverage.cpp LIBS pack_fits)

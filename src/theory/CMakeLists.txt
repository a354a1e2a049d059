# pack_theory: closed forms of the paper (counting formula, EOS, limits). Eigen only, no Ceres.
add_library(pack_theory STATIC theory.cpp)
target_link_libraries(pack_theory PUBLIC pack_core)

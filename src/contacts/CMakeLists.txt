# pack_contacts: cell-list neighbour search, contact network, Z and P(Z), rattler
# removal, force-balance counts, bond-orientational order. Needs pack_core only (no tessellation, no CGAL).
add_library(pack_contacts STATIC neighbour_grid.cpp contact_network.cpp force_balance.cpp bond_order.cpp)
target_link_libraries(pack_contacts PUBLIC pack_core)

pack_add_test(test_contacts SOURCES test_contacts.cpp test_force_balance.cpp test_jammed.cpp test_bond_order.cpp LIBS pack_contacts)
# Peer cross-check against LAMMPS compute coord/atom (skipped without lmp).
pack_add_test(test_contacts_lammps SOURCES test_contacts_lammps.cpp LIBS pack_contacts)
# The DEM's stored threshold flags against recomputed thresholds on a deposit at rest.
pack_add_test(test_force_balance_dem SOURCES test_force_balance_dem.cpp LIBS pack_contacts pack_dem)

pack_add_test(test_contacts SOURCES test_contacts.cpp test_force_balance.cpp test_jammed.cpp LIBS pack_contacts)
# Peer cross-check against LAMMPS compute coord/atom (skipped without lmp).
pack_add_test(test_contacts_lammps SOURCES test_contacts_lammps.cpp LIBS pack_contacts)

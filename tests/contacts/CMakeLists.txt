pack_add_test(test_contacts SOURCES test_contacts.cpp test_force_balance.cpp test_jammed.cpp LIBS pack_contacts)

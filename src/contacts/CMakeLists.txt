# pack_contacts: to be filled (see the module's issue).

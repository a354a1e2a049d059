# pack_theory: to be filled (see the module's issue).

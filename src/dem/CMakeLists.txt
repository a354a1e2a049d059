# pack_dem: to be filled (see the module's issue).

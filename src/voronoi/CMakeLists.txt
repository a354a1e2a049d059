# pack_voronoi: to be filled (see the module's issue).

# Unit and known-answer tests of pack_dem (kernels, parts, engine, protocol).
pack_add_test(test_dem_kernels SOURCES test_kernels.cpp LIBS pack_dem)
pack_add_test(test_dem_engine SOURCES test_engine.cpp LIBS pack_dem)

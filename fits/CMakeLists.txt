# pack_fits: Ceres fit models (issue 4).

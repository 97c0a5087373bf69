# fit module

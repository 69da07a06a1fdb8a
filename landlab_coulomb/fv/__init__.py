"""Finite volumes on the raster: reconstruction, Riemann fluxes, positivity and
the stage that assembles the terms of (39) (``docs/numerics.md``)."""

"""The raster: node kinds and neighbours, bed geometry, and the wet region.

Everything here depends on the grid alone, never on the flow's physics.
"""

"""The terms of the momentum balance (39), the mass balance (19) and the pore
pressure (59)/(63), one module per term.

Each module holds the per-cell physics of its term, with the paper's equation
number beside it; the finite-volume stage in :mod:`landlab_coulomb.fv.stage`
calls them in the order of ``docs/numerics.md``'s map.
"""

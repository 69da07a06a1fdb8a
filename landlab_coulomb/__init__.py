"""landlab_coulomb: Iverson & Denlinger (2001) Coulomb mixture flows for Landlab."""

from .coulomb_mixture_flow import CoulombMixtureFlow

__all__ = ["CoulombMixtureFlow"]
__version__ = "0.1.0"

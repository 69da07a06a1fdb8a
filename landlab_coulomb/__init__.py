"""landlab_coulomb: Iverson & Denlinger (2001) Coulomb mixture flows for Landlab."""

from .coulomb_mixture_flow import CoulombMixtureFlow
from .source_area_screener import SourceAreaScreener

__all__ = ["CoulombMixtureFlow", "SourceAreaScreener"]
__version__ = "0.1.0"

"""arsim: fast-time simulation of missed approaches, conventional against reinjection (ARS).

The package follows the paper "Fuel savings through missed approach maneuvers based on
aircraft reinjection" (Carmona et al.): SI units inside, aviation units only at the edges
(see :mod:`arsim.units`).
"""

__version__ = "0.1.0"

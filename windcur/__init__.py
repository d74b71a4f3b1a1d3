"""windcur: dead-reckoning correction for wind-generated currents.

The model is N. D. Kryukov and V. A. Shmatkov, "Account of wind currents in navigation"
(Учёт течений, генерируемых ветром, при плавании судов): the Ekman surface current from the
wind stress, the wave (Stokes) current, their deflection from the wind and their vector sum.
"""

__version__ = "0.1.0"

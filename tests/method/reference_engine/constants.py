"""Physical and method constants (docs/method.md: "Notation and the reference hulls", "Forward method 1", "Numbers the code uses")."""

import math
from typing import Final

G_MPS2: Final = 9.807  # the report's g; reproduces its printed Froude numbers to 1e-7

KN_TO_MPS: Final = 1852.0 / 3600.0
WAVELENGTH_PER_T1_SQ: Final = 1.56  # deep-water λ = g·T²/2π ≈ 1.56·T² [m]
TIED_SEA_T1_PER_SQRT_H: Final = 3.86  # tank steepness: T1 = 3.86·√H
# Sea physics (R4): the deep-water λ = g·T1²/2π (1.5608·T1² with this g; the method rounds it to 1.56).
DEEP_WATER_WAVELENGTH_PER_T1_SQ: Final = G_MPS2 / (2.0 * math.pi)
BREAKING_STEEPNESS: Final = 1.0 / 7.0  # Stokes/Michell limit H/λ of a deep-water wave
# The tank data's tied sea, H/λ with the same λ: 2π/(g·3.86²) ≈ 1/23.26. Steeper seas are flagged.
TIED_SEA_STEEPNESS: Final = 1.0 / (TIED_SEA_T1_PER_SQRT_H**2 * DEEP_WATER_WAVELENGTH_PER_T1_SQ)
K0: Final = TIED_SEA_T1_PER_SQRT_H**2 * WAVELENGTH_PER_T1_SQ  # 23.243376

# Reference hulls' Lpp/B and deadrise (Table 4-2-5, the values the report's numbers use).
LB_HULL_B: Final = 3.3
LB_HULL_A: Final = 5.65
BETA_REF_DEG: Final = 18.0
BETA_HULL_C_DEG: Final = 24.0

IMPACT_MITIGATION_FACTOR: Final = 0.9

# Statistics from the mean amplitude (STEP 8).
DOWN_SIGNIFICANT_PER_MEAN: Final = 1.60  # Rayleigh
DOWN_MAX1000_PER_MEAN: Final = 3.096
UP_SIGNIFICANT_PER_MEAN: Final = 2.0986  # Savitsky
UP_MAX1000_PER_MEAN: Final = 7.9078

# Data range of the Fn fits and the secant used past it.
FN_DATA_MAX: Final = 1.36
FN_SECANT_FROM: Final = 0.85
C_FLOOR: Final = 0.05

EULER_GAMMA: Final = 0.5772

# Envelope limits the method's domain (domain.py) is derived from, as well as the flags (envelope.py).
ENVELOPE_LPP_MIN_M: Final = 13.0
ENVELOPE_SPEED_MAX_KN: Final = 45.0
ENVELOPE_WAVELENGTH_MAX_M: Final = 81.0

"""softridge: wetting ridges on soft solids at large deformation, in JAX.

softridge computes in float64 but never changes JAX's global configuration on
import: call :func:`enable_x64` (the command line, tests and examples do) or set
the environment variable ``JAX_ENABLE_X64=1`` before the first solve.
"""

from . import asymptotics, linear
from ._config import enable_x64
from .beta import BetaResult, beta
from .continuation import ContinuationOptions
from .dissipation import DissipationFields, Sampling, dissipation_fields
from .errors import SolverError
from .material import Gent, NeoHookean
from .newton import NewtonOptions
from .parameters import RidgeParameters
from .resolution import PRESETS, Resolution
from .ridge import solve_ridge
from .solution import RidgeSolution

__version__ = "0.1.0"

__all__ = [
    "BetaResult",
    "DissipationFields",
    "Sampling",
    "asymptotics",
    "beta",
    "dissipation_fields",
    "linear",
    "ContinuationOptions",
    "Gent",
    "NeoHookean",
    "NewtonOptions",
    "PRESETS",
    "Resolution",
    "RidgeParameters",
    "RidgeSolution",
    "SolverError",
    "enable_x64",
    "solve_ridge",
]

"""softridge: wetting ridges on soft solids at large deformation, in JAX.

softridge computes in float64 but never changes JAX's global configuration on
import: call :func:`enable_x64` (the command line, tests and examples do) or set
the environment variable ``JAX_ENABLE_X64=1`` before the first solve.
"""

from . import asymptotics, data, linear, materials, rheology, tip, units
from ._config import enable_x64
from .beta import BetaResult, beta
from .compilation import enable_compilation_cache
from .continuation import ContinuationOptions
from .data import BetaData, load_beta_data, save_beta_data
from .differentiable import beta_value, ridge_height_value
from .dissipation import DissipationFields, Sampling, dissipation_fields
from .errors import SolverError
from .fit import FitResult, fit_beta, synthetic_beta_data
from .force import ForceResult, force_at
from .force_velocity import ForceVelocity, dissipation_force, dissipation_value
from .kernel import PowerLaw, PronyKernel
from .materials import Gent, Material, NeoHookean
from .newton import NewtonOptions
from .resolution import PRESETS, Resolution
from .rheology import ChassetThirion, Prony, PronyFit, Rheology, RheologyData, fit_prony, from_measurements
from .ridge import resolve_ridge, solve_ridge
from .scene import Scene, as_scene
from .solution import RidgeSolution
from .solver_cache import SolverCache, default_cache
from .sweep import cached_solution, load_sweep, save_sweep, sweep
from .units import Experiment

__version__ = "0.3.0"

__all__ = [
    "BetaData",
    "BetaResult",
    "Experiment",
    "FitResult",
    "beta_value",
    "data",
    "fit_beta",
    "force_at",
    "load_beta_data",
    "resolve_ridge",
    "ridge_height_value",
    "save_beta_data",
    "synthetic_beta_data",
    "units",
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
    "ForceResult",
    "Material",
    "PowerLaw",
    "Scene",
    "SolverCache",
    "as_scene",
    "default_cache",
    "enable_compilation_cache",
    "materials",
    "tip",
    "RidgeSolution",
    "SolverError",
    "enable_x64",
    "solve_ridge",
    "cached_solution",
    "load_sweep",
    "save_sweep",
    "sweep",
    "ChassetThirion",
    "ForceVelocity",
    "Prony",
    "PronyFit",
    "PronyKernel",
    "Rheology",
    "RheologyData",
    "dissipation_force",
    "dissipation_value",
    "fit_prony",
    "from_measurements",
    "rheology",
]

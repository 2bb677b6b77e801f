"""softridge: wetting ridges on soft solids at large deformation, in JAX.

softridge computes in float64 but never changes JAX's global configuration on
import: call :func:`enable_x64` (the command line, tests and examples do) or set
the environment variable ``JAX_ENABLE_X64=1`` before the first solve.
"""

import importlib
import importlib.util
import sys
import types
from typing import TYPE_CHECKING

# Public names and the module that defines each. They are imported on first use (PEP 562,
# the scientific-Python lazy-loading pattern of SPEC 1): `softridge --help` and `softridge
# linear` do not pay for the FEM, SciPy's sparse solvers or the plotting stack.
_SUBMODULES = ('asymptotics', 'data', 'linear', 'materials', 'rheology', 'tip', 'units')
_EXPORTS = types.MappingProxyType({
    "enable_x64": "_config",
    "BetaResult": "beta",
    "beta": "beta",
    "enable_compilation_cache": "compilation",
    "ContinuationOptions": "continuation",
    "BetaData": "data",
    "load_beta_data": "data",
    "save_beta_data": "data",
    "beta_value": "differentiable",
    "ridge_height_value": "differentiable",
    "DissipationFields": "dissipation",
    "Sampling": "dissipation",
    "dissipation_fields": "dissipation",
    "SolverError": "errors",
    "FitResult": "fit",
    "fit_beta": "fit",
    "synthetic_beta_data": "fit",
    "ForceResult": "force",
    "force_at": "force",
    "ForceVelocity": "force_velocity",
    "dissipation_force": "force_velocity",
    "dissipation_value": "force_velocity",
    "PowerLaw": "kernel",
    "PronyKernel": "kernel",
    "Gent": "materials",
    "Material": "materials",
    "NeoHookean": "materials",
    "NewtonOptions": "newton",
    "PRESETS": "resolution",
    "Resolution": "resolution",
    "ChassetThirion": "rheology",
    "Prony": "rheology",
    "PronyFit": "rheology",
    "Rheology": "rheology",
    "RheologyData": "rheology",
    "fit_prony": "rheology",
    "from_measurements": "rheology",
    "resolve_ridge": "ridge",
    "solve_ridge": "ridge",
    "Scene": "scene",
    "as_scene": "scene",
    "RidgeSolution": "solution",
    "SolverCache": "solver_cache",
    "default_cache": "solver_cache",
    "cached_solution": "sweep",
    "load_sweep": "sweep",
    "save_sweep": "sweep",
    "sweep": "sweep",
    "Experiment": "units",
})

if TYPE_CHECKING:  # the same names for type checkers and IDEs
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


def __getattr__(name):
    if name in _SUBMODULES:
        value = importlib.import_module(f".{name}", __name__)
    elif name in _EXPORTS:
        value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    elif not name.startswith("_") and importlib.util.find_spec(f"{__name__}.{name}") is not None:
        value = importlib.import_module(f".{name}", __name__)  # any other module, as an eager import had it
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value  # the next access is a plain attribute
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))


class _Package(types.ModuleType):
    """The package module. The import system binds every submodule to its package once it is
    loaded; where a public function is named like its module (`beta`, `sweep`), the package
    keeps the function, as an eager ``from .beta import beta`` would."""

    def __setattr__(self, name, value):
        if (name in _EXPORTS and isinstance(value, types.ModuleType)
                and value.__name__ == f"{self.__name__}.{_EXPORTS[name]}"):
            value = getattr(value, name)
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package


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

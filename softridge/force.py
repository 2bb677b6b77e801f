"""`force_at`: the dissipated power and force of one experiment, in SI units.

A workflow on top of `softridge.beta`: the experiment's dimensional numbers
(`softridge.units.Experiment`) give the scene, β follows, and D = β γ U (U/U*)^n.
"""

from __future__ import annotations

import dataclasses

from .beta import beta as compute_beta
from .checks import validate_n
from .scene import as_scene
from .units import Experiment


@dataclasses.dataclass(frozen=True)
class ForceResult:
    """β at the experiment's (s, θ_S, n) and the dissipated power [W/m] and force [N/m]."""

    beta: float
    power: float
    force: float
    s: float
    theta_s: float
    U_star: float
    n: float
    experiment: Experiment
    beta_result: object = dataclasses.field(default=None, repr=False, compare=False)  # the full BetaResult


def force_at(G, gamma_s, H, U, relaxation_time, n, *, gamma=None, theta_s=None, model=None, I_m=None,
             resolution="default") -> ForceResult:
    """Dissipated power and force per unit contact-line length for one experiment, in one call.

    Builds the :class:`Experiment` (validating every input), solves the ridge and computes β
    with :func:`softridge.beta.beta` at s = γ_s/(GH), θ_S and n, then D = β γ U (U/U*)^n
    and F = D/U.

    Parameters
    ----------
    G, gamma_s, H, U, relaxation_time : float or pint quantity
        As for :class:`Experiment`.
    n : float
        Chasset–Thirion exponent, in the open interval (0, 1).
    gamma, theta_s : float or pint quantity, optional
        Exactly one of γ [N/m] or θ_S [degrees], as for :class:`Experiment`.
    model : str
        Material model, "neo-hookean" or "gent".
    I_m : float, optional
        Gent's I_m > 0 (required for "gent").
    resolution : str
        Resolution preset passed to :func:`softridge.beta.beta`.

    Returns
    -------
    ForceResult
        β, D [W/m], F [N/m], s, θ_S [degrees], U* [m/s], n, the :class:`Experiment` and
        the full β result.

    Raises
    ------
    ValueError
        If an input is invalid (checked before any solve).

    Example
    -------
    >>> force_at(1e3, 0.036, 5e-6, 1e-6, 1e-3, 0.5, theta_s=120.0).force  # doctest: +SKIP
    """
    exp = Experiment(G, gamma_s, H, U, relaxation_time, gamma=gamma, theta_s=theta_s)
    n = validate_n(n)
    scene = as_scene(exp.s, exp.theta_s, model=model, I_m=I_m)
    res = compute_beta(scene, n=n, resolution=resolution)
    b = float(res.beta[0])
    return ForceResult(beta=b, power=exp.power(b, n), force=exp.force(b, n), s=exp.s, theta_s=exp.theta_s,
                       U_star=exp.U_star, n=n, experiment=exp, beta_result=res)


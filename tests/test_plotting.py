"""Plotting respects the user: returns Axes, draws into a given ax, leaves rcParams alone;
the mesh and field helpers draw what they say."""

import matplotlib

matplotlib.use("Agg")  # noqa: E402  (a test draws off-screen; the library never chooses)
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from softridge import plotting  # noqa: E402


@pytest.fixture(scope="module")
def sol(solve):
    return solve(1.0, 120.0, resolution="coarse")


def test_style_is_a_context_and_nothing_is_changed_globally(sol):
    before = dict(matplotlib.rcParams)
    backend = matplotlib.get_backend()
    with plotting.style():
        assert matplotlib.rcParams["font.family"] == ["serif"]
        plotting.plot_profile(sol)
    ax = plotting.plot_mesh(sol)
    assert dict(matplotlib.rcParams) == before and matplotlib.get_backend() == backend
    plt.close("all")
    assert ax is not None


@pytest.mark.parametrize("field", plotting.FIELDS)
def test_fields_draw_into_the_given_axes(sol, field):
    fig, ax = plt.subplots()
    out = plotting.plot_field(sol, field, ax=ax, lines=9, points=12)
    assert out is ax and (ax.collections or ax.images)
    values = np.concatenate([np.ravel(c.get_array()) for c in ax.collections if c.get_array() is not None])
    assert np.all(np.isfinite(values)) and values.size > 0
    if field == "det_F":
        assert np.abs(values - 1.0).max() < 0.05  # weak incompressibility (measured: 3.6e-2 at coarse)
    plt.close(fig)


def test_unknown_field_is_refused(sol):
    with pytest.raises(ValueError, match=r"^field must be one of \('det_F'"):
        plotting.plot_field(sol, "stress")


def test_mesh_is_mirrored_and_deformed(sol):
    fig, ax = plt.subplots()
    plotting.plot_mesh(sol, ax=ax, window=1.0, reference=False)
    xy = np.concatenate([np.asarray(line.get_xydata()) for line in ax.lines])
    xy = xy[np.all(np.isfinite(xy), axis=1)]
    assert xy[:, 0].min() == pytest.approx(-xy[:, 0].max())
    assert xy[:, 1].max() == pytest.approx(1.0 + sol.ridge_height, rel=1e-12)  # the tip, lifted by h_r
    plt.close(fig)

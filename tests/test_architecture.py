"""The shape of the package: layers import downward only, no private name crosses a
module, nothing below the faces imports plotting or labelled-array libraries at import,
and the only module-level mutable object is the default solver cache."""

import ast
import dataclasses
import importlib
import inspect
import os
import pathlib
import pkgutil

import numpy as np
import pytest

import softridge

ROOT = pathlib.Path(softridge.__file__).parent
# primitives → discretisation → solvers → scene results → workflows → faces
LAYERS = {
    0: {"_config", "compilation", "angles", "checks", "errors", "frozen", "solver_cache", "kernel", "element", "units",
        "rheology", "unique", "materials", "materials.base", "materials.neo_hookean", "materials.gent",
        "materials.yeoh", "materials.shifted"},
    1: {"mesh", "assembly", "energy", "blockwise", "locate", "scene", "resolution", "linear", "asymptotics"},
    2: {"linsolve", "newton", "continuation", "implicit"},
    3: {"solution", "ridge", "dissipation", "beta", "sensitivity", "tip", "export"},
    4: {"differentiable", "fit", "sweep", "cache", "processes", "data", "force", "force_velocity"},
    5: {"cli", "figures", "plotting", "__init__"},
}
LAYER = {m: k for k, ms in LAYERS.items() for m in ms}
HEAVY = ("matplotlib", "xarray", "distributed", "dask", "meshio", "pint")


def _modules():
    for path in sorted(ROOT.rglob("*.py")):
        name = path.relative_to(ROOT).with_suffix("").as_posix().replace("/", ".")
        yield name.removesuffix(".__init__") if name.endswith(".__init__") else name, path


def _imports(name, path):
    """(target module, imported names, at module level?) of every relative import."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name.rsplit(".", 1)[0] if "." in name or path.name == "__init__.py" else ""
    if path.name == "__init__.py":
        package = name if name != "__init__" else ""
    top = set(map(id, tree.body))
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = package.split(".") if package else []
            base = base[: len(base) - (node.level - 1)] if node.level > 1 else base
            mod = ".".join(base + ([node.module] if node.module else []))
            for alias in node.names:
                target = f"{mod}.{alias.name}" if f"{mod}.{alias.name}".lstrip(".") in LAYER else mod
                yield target.lstrip("."), alias.name, id(node) in top
        elif isinstance(node, (ast.Import, ast.ImportFrom)) and not getattr(node, "level", 0):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module]
            for n in names:
                yield "external:" + n, None, id(node) in top


def test_every_module_has_a_layer():
    assert {name for name, _ in _modules()} - {"__init__"} <= set(LAYER) | {""}, \
        sorted({name for name, _ in _modules()} - set(LAYER))


def test_layers_import_downward_only():
    bad = []
    for name, path in _modules():
        me = LAYER.get(name or "__init__", 5)
        for target, _, _ in _imports(name, path):
            if target.startswith("external:") or target == "":
                continue
            if LAYER.get(target, -1) > me:
                bad.append(f"{name} (layer {me}) imports {target} (layer {LAYER.get(target)})")
    assert not bad, "\n".join(bad)


def test_no_private_name_crosses_a_module():
    bad = []
    for name, path in _modules():
        for target, imported, _ in _imports(name, path):
            if imported and imported.startswith("_") and imported not in ("__version__",) and \
                    not target.startswith("external:"):
                bad.append(f"{name} imports {imported} from {target}")
        tree = ast.parse(path.read_text(encoding="utf-8"))
        modules = {a.asname or a.name for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.level
                   for a in n.names if a.name in {m.split(".")[-1] for m in LAYER}}
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in modules
                    and node.attr.startswith("_") and not node.attr.startswith("__")):
                bad.append(f"{name} uses {node.value.id}.{node.attr}")
    assert not bad, "\n".join(bad)


def test_nothing_below_the_faces_imports_plotting_or_xarray_at_import():
    bad = [f"{name} imports {t[9:]} at module level" for name, path in _modules() if LAYER.get(name, 5) < 5
           for t, _, top in _imports(name, path) if top and t.startswith("external:") and t[9:].split(".")[0] in HEAVY]
    assert not bad, "\n".join(bad)


def test_the_only_module_level_mutable_object_is_the_default_cache():
    found = []
    for info in pkgutil.walk_packages(softridge.__path__, "softridge."):
        mod = importlib.import_module(info.name)
        for attr, value in vars(mod).items():
            if attr.startswith("__") or inspect.ismodule(value) or inspect.isclass(value) or callable(value):
                continue
            mutable = (isinstance(value, (dict, list, set, bytearray))
                       or (isinstance(value, np.ndarray) and value.flags.writeable)
                       or (dataclasses.is_dataclass(value) and not type(value).__dataclass_params__.frozen)
                       or (type(value).__module__.startswith("softridge") and hasattr(value, "__dict__")
                           and not dataclasses.is_dataclass(value)))
            if mutable:
                found.append(f"{info.name}.{attr}")
    assert found == ["softridge.solver_cache._DEFAULT"], found


@pytest.mark.parametrize("module", ["softridge.scene", "softridge.ridge", "softridge.beta"])
def test_importing_the_core_does_not_load_matplotlib(module):
    import subprocess
    import sys

    code = f"import {module}, sys; print(any(m.startswith('matplotlib') for m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


@pytest.mark.parametrize("argv", [["--help"], ["linear", "--s", "1", "--theta", "120", "--n", "0.5"]])
def test_help_and_linear_theory_do_not_load_the_fem_or_plotting(argv):
    """`softridge --help` and `softridge linear` import neither matplotlib nor SciPy's sparse
    solvers (the package's names are loaded on first use)."""
    import subprocess
    import sys

    code = ("import sys, contextlib, io\nfrom softridge.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    try:\n        code = main(sys.argv[1:])\n    except SystemExit as e:\n        code = e.code\n"
            "heavy = sorted(m for m in sys.modules if m.split('.')[0] == 'matplotlib' or m.startswith('scipy.sparse')"
            " or m in ('softridge.ridge', 'softridge.assembly'))\n"
            "print(code, heavy)")
    out = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "0 []", out


def test_the_command_line_saves_its_figure_without_pyplot(tmp_path):
    """`softridge ridge --out` draws its PNG on a figure outside pyplot (pyplot's import is
    most of the plotting cost of a command-line call); the file is a PNG."""
    import subprocess
    import sys

    out = tmp_path / "ridge"
    code = ("import sys, contextlib, io\nfrom softridge.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n    code = main(sys.argv[1:])\n"
            "print(code, 'matplotlib.pyplot' in sys.modules, 'matplotlib.figure' in sys.modules)")
    argv = ["ridge", "--s", "1", "--theta", "120", "--resolution", "coarse", "--out", str(out)]
    env = dict(os.environ, SOFTRIDGE_COMPILATION_CACHE="off")
    printed = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True, check=True,
                             env=env).stdout
    assert printed.split() == ["0", "False", "True"], printed
    assert out.with_suffix(".png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_every_public_name_resolves():
    """The lazily loaded names of the package are all there, and each is the object its module
    defines (`softridge.beta` and `softridge.sweep` the functions, not their modules)."""
    import types

    for name in softridge.__all__:
        assert getattr(softridge, name) is not None, name
    assert callable(softridge.beta) and callable(softridge.sweep)
    assert not isinstance(softridge.beta, types.ModuleType)
    # every other module is an attribute of the package without its own import, as before
    for info in pkgutil.iter_modules(softridge.__path__):
        if info.name not in ("beta", "sweep", "__main__") and not info.name.startswith("_"):
            assert isinstance(getattr(softridge, info.name), types.ModuleType), info.name

"""Small Sphinx helpers of the softridge documentation.

* ``softridge-api-summary``: a table of ``softridge.__all__`` (always in step with it);
  ``softridge-api-constants``: its constants (which automodule leaves out).
* The module pages do not repeat what the top level already documents: a member of a
  module that ``softridge`` re-exports is documented once, as ``softridge.<name>``, and
  references to it by its short name link there.
* Every gallery page (``gallery/<example>``) gets links to download its executed
  notebook (``.ipynb``) and its jupytext source (``.py``).
* MathJax 3 is copied from the ``mathjax`` package into ``_static/mathjax``, so that
  the site shows its equations without a network.
"""

from __future__ import annotations

import inspect
import os
import re
import shutil
from importlib import resources
from pathlib import Path

from docutils import nodes
from docutils.statemachine import StringList
from executed_notebooks import executed
from sphinx import addnodes
from sphinx.util import logging
from sphinx.util.docutils import SphinxDirective

logger = logging.getLogger(__name__)

GALLERY = "gallery/"


def _top_level():
    import softridge

    return {name: getattr(softridge, name) for name in softridge.__all__}


def _kind(obj) -> str:
    if inspect.ismodule(obj):
        return "Modules"
    if inspect.isclass(obj):
        return "Exceptions" if issubclass(obj, BaseException) else "Classes"
    if callable(obj):
        return "Functions"
    return "Constants"


class ApiSummary(SphinxDirective):
    """An autosummary table of ``softridge.__all__``, grouped by kind, sorted by name."""

    has_content = False
    option_spec = {}

    def run(self):
        groups: dict[str, list[str]] = {}
        for name, obj in _top_level().items():
            groups.setdefault(_kind(obj), []).append(name)
        lines = []
        for kind in ("Functions", "Classes", "Exceptions", "Constants", "Modules"):
            if kind not in groups:
                continue
            lines += [f".. rubric:: {kind}", "", ".. autosummary::", ""]
            for name in sorted(groups[kind], key=str.lower):
                obj = _top_level()[name]
                # a function that hides its module's name is documented in that module
                target = (f"{obj.__module__}.{obj.__qualname__}" if name in _shadowing(self.env.app)
                          else f"softridge.{name}")
                lines.append(f"   ~{target}")
            lines.append("")
        node = nodes.container()
        self.state.nested_parse(StringList(lines, source="softridge-api-summary"), self.content_offset, node)
        return node.children


class ApiConstants(SphinxDirective):
    """``autodata`` of each constant in ``softridge.__all__`` (automodule documents data only
    where it is assigned, and these are imported)."""

    def run(self):
        lines = [f".. autodata:: softridge.{name}" for name, obj in _top_level().items() if _kind(obj) == "Constants"]
        node = nodes.container()
        self.state.nested_parse(StringList(lines, source="softridge-api-constants"), self.content_offset, node)
        return node.children


def skip_reexported(app, what, name, obj, skip, options):
    """In a module page, skip what ``softridge`` re-exports (it is documented at the top level)."""
    if what != "module" or skip:
        return None
    current = getattr(getattr(app.env, "current_document", None), "autodoc_module", None)
    if current is None:  # Sphinx < 8.2
        current = app.env.temp_data.get("autodoc:module")
    if not current:
        return None
    if current == "softridge":  # a name that is also a module with its own page lives there
        return True if name in _shadowing(app) else None
    exported = _top_level()
    if name in exported and exported[name] is obj and not inspect.ismodule(obj) and name not in _shadowing(app):
        return True
    return None


def _shadowing(app) -> set:
    """Top-level names that hide a documented submodule of the same name (``softridge.sweep``)."""
    return {name for name, obj in _top_level().items()
            if not inspect.ismodule(obj) and (Path(app.srcdir) / "api" / f"{name}.rst").is_file()}


class ReexportNote(SphinxDirective):
    """``softridge-reexported:: softridge.scene``: a line naming the re-exported members of a module."""

    required_arguments = 1

    def run(self):
        import importlib

        module = importlib.import_module(self.arguments[0])
        names = sorted({name for name, obj in _top_level().items()
                        if not inspect.ismodule(obj) and getattr(module, name, None) is obj
                        and name not in _shadowing(self.env.app)}, key=str.lower)
        if not names:
            return []
        refs = ", ".join(f":py:obj:`softridge.{n}`" for n in names)
        text = f"Also defined or imported here, and documented at the top level: {refs}."
        node = nodes.container()
        self.state.nested_parse(StringList([text], source=self.arguments[0]), self.content_offset, node)
        return node.children


_LITERAL = re.compile(r"(``.+?``|`[^`]+`_?|:[a-z:]+:`[^`]+`)")
_BAR = re.compile(r"(?<!\\)\|")


def escape_bars(app, what, name, obj, options, lines):
    """Docstrings write absolute values as plain text, ``|X|``; reST would read a substitution.

    Bars are escaped outside inline literals and roles, literal blocks, doctests and tables.
    """
    literal_indent = None
    previous = ""
    for i, line in enumerate(lines):
        stripped = line.lstrip()
        indent = len(line) - len(stripped)
        if literal_indent is not None:
            if stripped and indent <= literal_indent:
                literal_indent = None
            else:
                previous = line
                continue
        if previous.rstrip().endswith("::") and not stripped:
            literal_indent = len(previous) - len(previous.lstrip())
        previous = line if stripped else previous
        if not stripped or stripped.startswith((">>>", "... ", "|", "+-", "+=")):
            continue
        parts = _LITERAL.split(line)
        lines[i] = "".join(part if k % 2 else _BAR.sub(r"\\|", part) for k, part in enumerate(parts))


class Unexecuted(SphinxDirective):
    """The examples shown but not executed (``softridge_unexecuted`` in conf.py), with the reasons."""

    def run(self):
        unexecuted = self.config.softridge_unexecuted
        if not unexecuted:
            lines = ["Every example is executed."]
        else:
            lines = ["These examples are shown but not executed, since they cannot run as a notebook as "
                     "they stand:", ""]
            lines += [f"* {{doc}}`{stem} <gallery/{stem}>`: {'; '.join(why)}." for stem, why in unexecuted.items()]
        node = nodes.container()
        self.state.nested_parse(StringList(lines, source="softridge-unexecuted"), self.content_offset, node)
        return node.children


def resolve_to_top_level(app, env, node, contnode):
    """A docstring's `as_scene` or `dissipation.Sampling` links to ``softridge.<name>`` when
    ``softridge`` exports that name (it is documented there, not in its module)."""
    if node.get("refdomain") != "py":
        return None
    name = node["reftarget"].removesuffix("()").rsplit(".", 1)[-1]
    exported = _top_level()
    if name not in exported or inspect.ismodule(exported[name]):
        return None
    entry = env.get_domain("py").objects.get(f"softridge.{name}")
    if entry is None:
        return None
    from sphinx.util.nodes import make_refnode

    return make_refnode(app.builder, node["refdoc"], entry.docname, entry.node_id, contnode, f"softridge.{name}")


def gallery_downloads(app, doctree):
    """Links to the executed notebook and the jupytext source at the top of a gallery page."""
    docname = app.env.docname
    if not docname.startswith(GALLERY) or docname == GALLERY.rstrip("/"):
        return
    stem = docname[len(GALLERY):]
    notebook = Path(app.outdir).parent / "jupyter_execute" / f"{docname}.ipynb"
    para = nodes.paragraph(classes=["gallery-downloads"])
    para += nodes.Text("Download this example: ")
    executed = stem not in app.config.softridge_unexecuted
    targets = [(notebook, f"{stem}.ipynb", " (notebook, executed in quick mode)" if executed else " (notebook)"),
               (Path(app.srcdir) / f"{docname}.py", f"{stem}.py", " (jupytext percent script)")]
    for i, (path, label, note) in enumerate(targets):
        if not path.is_file():
            logger.warning(f"gallery: {path} is missing", location=docname)
            continue
        # "/…" is relative to the source folder (the gallery folder is a link to examples/)
        target = "/" + Path(os.path.relpath(path.resolve(), Path(app.srcdir).resolve())).as_posix()
        ref = addnodes.download_reference("", "", refdoc=docname, refexplicit=True, reftarget=target,
                                          refdomain="", reftype="download")
        ref += nodes.literal(label, label)
        if i:
            para += nodes.Text(" · ")
        para += ref
        para += nodes.Text(note)
    sections = list(doctree.findall(nodes.section))
    if sections:  # after the page title
        title = sections[0].next_node(nodes.title)
        title.parent.insert(title.parent.index(title) + 1, para)
    else:
        doctree.insert(0, para)


def read_example(text: str, **kwargs):
    """An example script as a notebook (jupytext percent format), Python kernel by default.

    Where the test suite has executed the same example against the same softridge
    (`executed_notebooks.execution_key`), its executed notebook is used: conf.py then
    excludes it from execution, and myst-nb shows its outputs.

    Scripts without a jupytext header carry no kernel or language; a notebook needs both
    (for its syntax highlighting and for the kernel that executes it).
    """
    import jupytext

    done = executed(text)
    notebook = done if done is not None else jupytext.reads(text, fmt="py:percent", **kwargs)
    notebook.metadata.setdefault("kernelspec", {"display_name": "Python 3", "language": "python", "name": "python3"})
    notebook.metadata.setdefault("language_info", {"name": "python", "pygments_lexer": "ipython3"})
    return notebook


def fix_known_links(app, docname, source):
    """Links that are broken in a page's source itself (reported, to be fixed there).

    ``measurements-0.2.md`` (in ``docs/``) names its figures and ``timings.md`` by their paths from
    the repository's root, ``docs/figures/…``, which are broken from ``docs/`` (on GitHub too).
    """
    if docname == "measurements-0.2":
        source[0] = source[0].replace('src="docs/figures/', 'src="figures/').replace("](docs/figures/", "](figures/")


def copy_mathjax(app, exception):
    """MathJax 3 (ES5 build: the TeX input, CHTML output and its fonts) into _static/mathjax."""
    if exception is not None or app.builder.format != "html":
        return
    src = resources.files("mathjax") / "static" / "mathjax" / "es5"
    dst = Path(app.outdir) / "_static" / "mathjax"
    with resources.as_file(src) as es5:
        dst.mkdir(parents=True, exist_ok=True)
        shutil.copy2(es5 / "tex-chtml.js", dst / "tex-chtml.js")
        for part in ("input/tex/extensions", "output/chtml/fonts/woff-v2", "ui", "a11y", "adaptors"):
            if (es5 / part).is_dir():
                shutil.copytree(es5 / part, dst / part, dirs_exist_ok=True)


def setup(app):
    app.add_directive("softridge-api-summary", ApiSummary)
    app.add_directive("softridge-api-constants", ApiConstants)
    app.add_directive("softridge-reexported", ReexportNote)
    app.add_directive("softridge-unexecuted", Unexecuted)
    app.add_config_value("softridge_unexecuted", {}, "env")
    app.connect("autodoc-skip-member", skip_reexported)
    app.connect("autodoc-process-docstring", escape_bars)
    app.connect("missing-reference", resolve_to_top_level)
    app.connect("doctree-read", gallery_downloads, priority=400)  # before the download collector (500)
    app.connect("build-finished", copy_mathjax)
    app.connect("source-read", fix_known_links)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}

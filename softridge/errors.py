"""Exceptions raised by softridge."""

from __future__ import annotations


class SolverError(RuntimeError):
    """A solve did not converge. ``diagnostics`` holds what happened and what to try:
    residual history, Newton iterations, the continuation load reached, a suggestion."""

    def __init__(self, message: str, diagnostics: dict | None = None):
        self.diagnostics = dict(diagnostics or {})
        hint = self.diagnostics.get("suggestion")
        super().__init__(message + (f" Suggestion: {hint}" if hint else ""))

"""Exceptions raised by softridge."""

from __future__ import annotations


class SolverError(RuntimeError):
    """A solve did not converge. ``diagnostics`` holds what happened and what to try:
    residual history, Newton iterations, the continuation load reached, a suggestion."""

    def __init__(self, message: str, diagnostics: dict | None = None):
        self.message = message
        self.diagnostics = dict(diagnostics or {})
        super().__init__(message)

    def __str__(self) -> str:  # the suggestion as it stands (callers may refine it)
        hint = self.diagnostics.get("suggestion")
        return self.message + (f" Suggestion: {hint}" if hint else "")

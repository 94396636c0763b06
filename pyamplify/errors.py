"""User-facing errors: each names the file, the field and the fix."""
from __future__ import annotations


class AmplifyError(Exception):
    """Base class: the CLI prints ``str(err)`` on one line and exits non-zero."""


class DataError(AmplifyError):
    """Bad input data: message names the file, the field and how to fix it."""

    def __init__(self, message: str, *, file: str | None = None, field: str | None = None,
                 fix: str | None = None) -> None:
        parts = [f"{file}: " if file else "", f"{field}: " if field else "", message]
        if fix:
            parts.append(f" (fix: {fix})")
        super().__init__("".join(parts))
        self.file, self.field, self.fix = file, field, fix


class ModelError(AmplifyError):
    """The model or problem statement is inconsistent with its data."""

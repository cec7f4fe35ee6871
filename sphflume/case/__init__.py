"""The case: a TOML file validated into a typed, frozen object (fields, model, validate)."""

from .fields import SECTIONS
from .model import Case
from .validate import (
                       CaseError,
                       apply_overrides,
                       field_table,
                       from_dict,
                       load,
                       measured_profiles,
                       parse_value,
                       resolve,
                       warnings_for,
)

__all__ = ["SECTIONS", "Case", "CaseError", "apply_overrides", "field_table", "from_dict", "load",
           "measured_profiles", "parse_value", "resolve", "warnings_for"]

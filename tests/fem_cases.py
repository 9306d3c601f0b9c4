"""Synthetic uniform-blade cases for the classical-FEM tests: the validation package's writer."""
from rotor_exudyn.validation.uniform_blade import COLUMNS, uniform_case  # noqa: F401

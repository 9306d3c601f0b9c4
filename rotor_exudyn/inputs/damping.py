"""The ``[damping]`` table of a flight case: the damping the structural model adds.

Prescribed airloads carry no aerodynamic damping (the seed paper's "measured airloads problem"),
so the rigid flap mode at about 1.04/rev is nearly undamped and resonant with 1/rev. The paper adds
4 % (counter 8534) and 5 % (counter 9017) of critical damping "in flap" to reproduce the measured
1/rev flapping. How that damping is applied, distributed along the span like aerodynamic damping,
is ``rotor_exudyn.flight.damping``; this module only reads and checks the numbers.

Keys (all optional; fractions of critical damping)::

    flap_ratio                   rigid flap mode                          default 0.0
    lag_ratio                    rigid lag mode                           default 0.0
    structural_ratio             stiffness-proportional beam damping,     default 0.0
                                 as the ratio it gives at ...
    structural_frequency_per_rev ... this frequency [per rev]             default 5.0
"""
from __future__ import annotations

from dataclasses import dataclass

from rotor_exudyn.inputs.toml_table import TomlTable

DAMPING_KEYS = ("flap_ratio", "lag_ratio", "structural_ratio", "structural_frequency_per_rev")
# A ratio at or above critical damping is no longer a small correction for missing aerodynamic
# damping: it clamps the mode. Reject it as a probable unit mistake (per cent written as 4, not 0.04).
MAX_DAMPING_RATIO = 1.0


@dataclass(frozen=True)
class DampingSpec:
    """Damping added to the structural model, as fractions of critical (dimensionless).

    Fields
    ------
    flap_ratio : damping ratio of the rigid flap mode, from dampers distributed along the span
    lag_ratio : the same for the rigid lag mode
    structural_ratio : stiffness-proportional damping of the elastic beam, zeta = beta omega / 2,
        equal to this ratio at ``structural_frequency_per_rev``
    structural_frequency_per_rev : reference frequency of ``structural_ratio`` [per rev]
    """

    flap_ratio: float = 0.0
    lag_ratio: float = 0.0
    structural_ratio: float = 0.0
    structural_frequency_per_rev: float = 5.0


def parse_damping(table: TomlTable | None) -> DampingSpec:
    """The checked ``[damping]`` table; None (table absent) gives the documented defaults."""
    if table is None:
        return DampingSpec()
    table.reject_unknown_keys(DAMPING_KEYS)
    defaults = DampingSpec()
    ratios = {key: _ratio(table, key, getattr(defaults, key)) for key in DAMPING_KEYS[:3]}
    frequency = table.real("structural_frequency_per_rev", default=defaults.structural_frequency_per_rev)
    if frequency <= 0.0:
        raise table.fail("structural_frequency_per_rev", "must be > 0", frequency)
    return DampingSpec(**ratios, structural_frequency_per_rev=frequency)


def _ratio(table: TomlTable, key: str, default: float) -> float:
    value = table.real(key, default=default)
    if not 0.0 <= value < MAX_DAMPING_RATIO:
        raise table.fail(key, f"must lie in [0, {MAX_DAMPING_RATIO:g}) (a fraction of critical damping: 4 % is 0.04)", value)
    return value

"""Named parameter sets that the comparison trains beside the GA-found ones.

``original`` is baselines HER's values (the paper's "original" column); ``paper_table1`` is the
GA-found column of the paper's Table 1, taken from ``gaher.published.PAPER_TABLE1``, never retyped.
A set names the six searched parameters; every other training option comes from the config.
"""

from __future__ import annotations

from gaher.config import ORIGINAL_PARAMS, SEARCHED_PARAMS
from gaher.published import PAPER_TABLE1

ORIGINAL = "original"
PAPER_TABLE1_SET = "paper_table1"

PARAM_SETS: dict[str, dict[str, float]] = {
    ORIGINAL: {name: ORIGINAL_PARAMS[name] for name in SEARCHED_PARAMS},
    PAPER_TABLE1_SET: {name: PAPER_TABLE1[name][1] for name in SEARCHED_PARAMS},
}
"""Set name -> the six searched parameters, in the paper's order."""


def param_set(name: str) -> dict[str, float]:
    """The parameters of the named set, or a ValueError that names it and the known sets."""
    try:
        return dict(PARAM_SETS[name])
    except KeyError:
        raise ValueError(f"unknown parameter set {name!r}; choose one of: {', '.join(PARAM_SETS)}") from None

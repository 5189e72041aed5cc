"""How numbers and text are written in the tables, the report's macros and the figures.

Shared by tables, numbers and plots, so that no renderer imports another: '0.88' not '0.880',
'12.6 [10.2, 15]' for a mean and its interval, '12,500' env steps, 'n/a' for what is missing.
"""

from __future__ import annotations

from collections.abc import Iterable

import pandas as pd

NA = "n/a"


def fmt_number(value: float, decimals: int) -> str:
    """``value`` at ``decimals`` decimals, trailing zeros dropped ('0.880' -> '0.88'); NaN -> 'n/a'."""
    if value is None or pd.isna(value):
        return NA
    text = f"{value:.{decimals}f}"
    return text.rstrip("0").rstrip(".") if "." in text else text


def fmt_interval(mean: float, low: float, high: float, decimals: int) -> str:
    """'12.6 [10.2, 15]': a mean and its interval; 'n/a' when there is no mean."""
    if pd.isna(mean):
        return NA
    return f"{fmt_number(mean, decimals)} [{fmt_number(low, decimals)}, {fmt_number(high, decimals)}]"


def fmt_steps(value: float) -> str:
    """Env steps with thousands separators ('12,500'); NaN -> 'n/a'."""
    return NA if pd.isna(value) else f"{value:,.0f}"


def fmt_steps_interval(mean: float, low: float, high: float) -> str:
    """'1,250 [1,000, 1,500]': env steps with their interval; 'n/a' when there is no mean."""
    return NA if pd.isna(mean) else f"{fmt_steps(mean)} [{fmt_steps(low)}, {fmt_steps(high)}]"


def count_text(counts: Iterable[int]) -> str:
    """'3' when every group has 3, '2 to 3' when they differ, 'n/a' with no groups."""
    values = sorted(set(int(c) for c in counts))
    if not values:
        return NA
    return str(values[0]) if len(values) == 1 else f"{values[0]} to {values[-1]}"


def counted(count: int | str, noun: str) -> str:
    """'1 GA run', '3 GA runs', '2 to 3 GA runs': ``noun`` in the singular only for a count of one."""
    return f"{count} {noun}" if str(count) == "1" else f"{count} {noun}s"


_TEX_SPECIAL = {"\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_",
                "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}",
                # In LaTeX's default OT1 text encoding a bare > prints as an inverted question mark.
                ">": r"\textgreater{}", "<": r"\textless{}"}


def tex_escape(text: str) -> str:
    """``text`` with LaTeX's special characters escaped, for use in running text or a cell."""
    return "".join(_TEX_SPECIAL.get(ch, ch) for ch in str(text))

"""Binary chromosome <-> parameter values: 11 bits per searched parameter, three decimals.

A genome is a 1-D ``numpy.uint8`` array of 0/1, one 11-bit slot per searched parameter in the
paper's order (``SEARCHED_PARAMS``). Values are computed in integer thousandths ("milli"), so a
decoded value is exactly ``k / 1000`` and prints as at most three decimals.

Two decodings (``decoding`` in the GA config):

``paper``
    The paper's intent: the 2^11 codes of a slot, read big-endian, map uniformly onto [lo, hi],
    rounded to 0.001: ``milli = lo + round(code * (hi - lo) / 2047)``. The step is at most
    1/2047 < 0.0005, so every three-decimal value in [lo, hi] has a code.

``original``
    What the original code's ``decode_function`` did: a window of the slot read big-endian as an
    integer ``code``, value ``min(code / 1000, 1)`` (then clipped into [lo, hi], a no-op with the
    default bounds). Its slices on the 66-bit genome were ``[0:10] [11:21] [22:33] [34:44]
    [45:55] [56:66]``; relative to each 11-bit slot these are the windows in ``ORIGINAL_WINDOWS``
    (five genes read 10 bits, Q_lr 11; bits 10, 21, 33, 44, 55 are never read). We apply each
    gene's window to its own slot, so with all six searched the layout is exactly the original's,
    and with a subset each gene keeps its own quirk.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from gaher.config import SEARCHED_PARAMS

BITS_PER_PARAM = 11
MAX_CODE = 2**BITS_PER_PARAM - 1  # 2047

ORIGINAL_WINDOWS: dict[str, tuple[int, int]] = {
    "polyak": (0, 10),
    "gamma": (0, 10),
    "q_lr": (0, 11),
    "pi_lr": (1, 11),
    "random_eps": (1, 11),
    "noise_eps": (1, 11),
}
"""Bits [start, stop) of a parameter's 11-bit slot that the original code read."""


def _big_endian(bits: np.ndarray) -> int:
    return int(sum(int(b) << (len(bits) - 1 - i) for i, b in enumerate(bits)))


def _to_bits(code: int, width: int) -> list[int]:
    return [(code >> (width - 1 - i)) & 1 for i in range(width)]


@dataclass(frozen=True)
class Encoding:
    """How a genome maps to the searched parameters; built from a validated GA config."""

    searched: tuple[str, ...]
    bounds_milli: tuple[tuple[int, int], ...]  # per searched parameter, in thousandths
    decoding: str = "paper"

    @classmethod
    def from_config(cls, config: dict[str, Any]) -> Encoding:
        bounds = tuple((round(config["bounds"][p][0] * 1000), round(config["bounds"][p][1] * 1000))
                       for p in config["searched"])
        return cls(tuple(config["searched"]), bounds, config["decoding"])

    def __post_init__(self) -> None:
        if not self.searched or any(p not in SEARCHED_PARAMS for p in self.searched):
            raise ValueError(f"searched = {self.searched!r} must be a non-empty subset of {SEARCHED_PARAMS}")
        if len(self.bounds_milli) != len(self.searched):
            raise ValueError("bounds_milli needs one (lo, hi) pair per searched parameter")
        if any(not 0 <= lo < hi <= 1000 for lo, hi in self.bounds_milli):
            raise ValueError(f"bounds_milli = {self.bounds_milli!r} must satisfy 0 <= lo < hi <= 1000")
        if self.decoding not in ("paper", "original"):
            raise ValueError(f"decoding = {self.decoding!r} must be 'paper' or 'original'")

    @property
    def length(self) -> int:
        """Genome length in bits."""
        return BITS_PER_PARAM * len(self.searched)

    def _slot(self, genome: np.ndarray, k: int) -> np.ndarray:
        return genome[k * BITS_PER_PARAM:(k + 1) * BITS_PER_PARAM]

    def decode_milli(self, genome: np.ndarray) -> dict[str, int]:
        """Searched parameter -> value in thousandths."""
        genome = self._check(genome)
        values = {}
        for k, (name, (lo, hi)) in enumerate(zip(self.searched, self.bounds_milli, strict=True)):
            slot = self._slot(genome, k)
            if self.decoding == "paper":
                code = _big_endian(slot)
                # lo + round-half-up(code * span / 2047), in exact integer arithmetic.
                values[name] = lo + (2 * (hi - lo) * code + MAX_CODE) // (2 * MAX_CODE)
            else:
                start, stop = ORIGINAL_WINDOWS[name]
                values[name] = min(max(min(_big_endian(slot[start:stop]), 1000), lo), hi)
        return values

    def decode(self, genome: np.ndarray) -> dict[str, float]:
        """Searched parameter -> value (an exact three-decimal float)."""
        return {name: milli / 1000 for name, milli in self.decode_milli(genome).items()}

    def encode(self, values: dict[str, float]) -> np.ndarray:
        """A genome that decodes to ``values`` (three-decimal values within the bounds).

        Many genomes decode to the same values; this returns the one with the nearest code
        (``paper``) or the plain code with unread bits 0 (``original``).
        """
        genome = np.zeros(self.length, dtype=np.uint8)
        for k, (name, (lo, hi)) in enumerate(zip(self.searched, self.bounds_milli, strict=True)):
            value = values[name]
            milli = round(value * 1000)
            if abs(value * 1000 - milli) > 1e-6 or not lo <= milli <= hi:
                raise ValueError(f"{name} = {value!r} is not a three-decimal value in "
                                 f"[{lo / 1000:g}, {hi / 1000:g}]")
            if self.decoding == "paper":
                span = hi - lo
                code = (2 * (milli - lo) * MAX_CODE + span) // (2 * span)
                genome[k * BITS_PER_PARAM:(k + 1) * BITS_PER_PARAM] = _to_bits(code, BITS_PER_PARAM)
            else:
                start, stop = ORIGINAL_WINDOWS[name]
                offset = k * BITS_PER_PARAM
                genome[offset + start:offset + stop] = _to_bits(milli, stop - start)
        return genome

    def _check(self, genome: np.ndarray) -> np.ndarray:
        genome = np.asarray(genome)
        if genome.shape != (self.length,) or not np.isin(genome, (0, 1)).all():
            raise ValueError(f"a genome must be {self.length} bits of 0/1, got shape {genome.shape}")
        return genome


def genome_to_str(genome: np.ndarray) -> str:
    """'0110...' with a space between 11-bit slots, so each parameter's bits can be read."""
    text = "".join(str(int(b)) for b in genome)
    return " ".join(text[i:i + BITS_PER_PARAM] for i in range(0, len(text), BITS_PER_PARAM))


def genome_from_str(text: str) -> np.ndarray:
    """Inverse of :func:`genome_to_str` (spaces are ignored)."""
    digits = text.replace(" ", "")
    if not digits or set(digits) - {"0", "1"}:
        raise ValueError(f"a bit string holds only 0, 1 and spaces: {text!r}")
    return np.array([int(c) for c in digits], dtype=np.uint8)

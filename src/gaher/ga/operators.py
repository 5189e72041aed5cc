"""GA operators, grouped by kind, DEAP-like but with an explicit ``numpy.random.Generator``.

One signature per kind, parameters keyword-only (their defaults live in ``REGISTRY``); inputs are
never modified; genomes are 1-D ``uint8`` arrays of 0/1.

- initialisation: ``(n, length, rng) -> (n, length) array``
- selection: ``(fitness, k, rng, **params) -> (k,) indices into the population``
- crossover: ``(parent1, parent2, rng, **params) -> (child1, child2)``
- mutation: ``(genome, rng, **params) -> genome``
- elitism (deterministic): ``(fitness, k) -> indices of the k best``

Every random operator draws only from the ``rng`` it is given, in a documented order, so a
seeded Generator fixes its result exactly.

``REGISTRY`` names the operators a GA config may choose (``operators: {kind: {name, params}}``,
as DEAP's toolbox registers them by name): a new operator is a function here and one entry there.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

# --- initialisation -----------------------------------------------------------------------

def random_genomes(n: int, length: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` genomes of independent fair bits (one ``rng.integers`` call, row by row)."""
    return rng.integers(0, 2, size=(n, length), dtype=np.uint8)


# --- selection ------------------------------------------------------------------------------

def _fitness_array(fitness: np.ndarray) -> np.ndarray:
    values = np.asarray(fitness, dtype=float)
    if values.ndim != 1 or values.size < 1 or not np.isfinite(values).all():
        raise ValueError(f"fitness must be a non-empty 1-D array of finite numbers, got {fitness!r}")
    return values


def ranks(fitness: np.ndarray) -> np.ndarray:
    """Rank 0 (worst) .. N-1 (best); tied individuals share the mean of their ranks.

    Sharing ties keeps selection independent of population order: when many runs never reach
    the threshold (fitness 0) they all get the same chance, not one decided by their slot.
    """
    values = _fitness_array(fitness)
    _, inverse, counts = np.unique(values, return_inverse=True, return_counts=True)
    first = np.cumsum(counts) - counts
    return (first + (counts - 1) / 2)[inverse]


def linear_ranking_probabilities(fitness: np.ndarray, pressure: float) -> np.ndarray:
    """p_i = (2 - s)/N + 2 i (s - 1) / (N (N - 1)), i the rank from worst (0) to best (N - 1).

    ``s`` (the selective pressure, in [1, 2]) is the expected number of copies of the best
    individual; s = 1 is uniform. The p_i sum to 1 (we normalise anyway against rounding),
    unlike the original code, whose unnormalised weights summed to N.
    """
    if not 1.0 <= pressure <= 2.0:
        raise ValueError(f"selective pressure {pressure!r} must lie in [1, 2]")
    rank = ranks(fitness)
    n = rank.size
    if n == 1:
        return np.ones(1)
    p = (2.0 - pressure) / n + 2.0 * rank * (pressure - 1.0) / (n * (n - 1))
    return p / p.sum()


def select_linear_ranking(fitness: np.ndarray, k: int, rng: np.random.Generator, *,
                          pressure: float) -> np.ndarray:
    """``k`` indices drawn independently (with replacement) with linear ranking probabilities.

    Draws ``rng.random(k)`` and inverts the cumulative distribution (roulette wheel on ranks).
    """
    p = linear_ranking_probabilities(fitness, pressure)
    cdf = np.cumsum(p)
    cdf /= cdf[-1]
    picks = np.searchsorted(cdf, rng.random(k), side="right")
    return np.minimum(picks, p.size - 1).astype(np.int64)


def select_tournament(fitness: np.ndarray, k: int, rng: np.random.Generator, *, size: int) -> np.ndarray:
    """``k`` tournaments of ``size`` aspirants each (drawn uniformly, with replacement, in one
    ``rng.integers(0, N, (k, size))`` call); each returns its fittest aspirant, the first drawn among
    equals, so tied fitness wins by chance and not by slot (DEAP's ``selTournament``)."""
    values = _fitness_array(fitness)
    aspirants = rng.integers(0, values.size, size=(k, size))
    return aspirants[np.arange(k), np.argmax(values[aspirants], axis=1)].astype(np.int64)


# --- crossover ------------------------------------------------------------------------------

def uniform_crossover(parent1: np.ndarray, parent2: np.ndarray, rng: np.random.Generator, *,
                      swap_prob: float) -> tuple[np.ndarray, np.ndarray]:
    """Swap each bit between the parents with probability ``swap_prob`` (one ``rng.random(L)``).

    Where a draw is < ``swap_prob`` child 1 takes parent 2's bit and child 2 parent 1's;
    elsewhere each child keeps its own parent's bit.
    """
    a, b = np.asarray(parent1, dtype=np.uint8), np.asarray(parent2, dtype=np.uint8)
    if a.shape != b.shape or a.ndim != 1:
        raise ValueError(f"parents must be 1-D genomes of one length, got {a.shape} and {b.shape}")
    swap = rng.random(a.size) < swap_prob
    return np.where(swap, b, a), np.where(swap, a, b)


# --- mutation -------------------------------------------------------------------------------

def flip_mutation(genome: np.ndarray, rng: np.random.Generator, *, rate: float) -> np.ndarray:
    """Flip each bit independently with probability ``rate`` (one ``rng.random(L)``)."""
    bits = np.asarray(genome, dtype=np.uint8)
    return bits ^ (rng.random(bits.size) < rate).astype(np.uint8)


# --- elitism --------------------------------------------------------------------------------

def best_indices(fitness: np.ndarray, k: int) -> np.ndarray:
    """Indices of the ``k`` fittest, best first; ties go to the lower index."""
    values = _fitness_array(fitness)
    order = np.lexsort((np.arange(values.size), -values))
    return order[:k].astype(np.int64)


# --- registry -------------------------------------------------------------------------------

@dataclass(frozen=True)
class Param:
    """One keyword parameter of a registered operator: its default and allowed closed range."""

    default: float
    lo: float
    hi: float = math.inf
    integer: bool = False

    def allowed(self) -> str:
        kind = "an integer" if self.integer else "a number"
        return f"{kind} >= {self.lo:g}" if math.isinf(self.hi) else f"{kind} in [{self.lo:g}, {self.hi:g}]"

    def admits(self, value: Any) -> bool:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            return False
        return (isinstance(value, int) or not self.integer) and self.lo <= value <= self.hi


@dataclass(frozen=True)
class Operator:
    """A registered operator: the function and the keyword parameters a config may set."""

    function: Callable[..., Any]
    params: dict[str, Param]


REGISTRY: dict[str, dict[str, Operator]] = {
    "selection": {
        "linear_ranking": Operator(select_linear_ranking, {"pressure": Param(1.5, 1.0, 2.0)}),
        "tournament": Operator(select_tournament, {"size": Param(3, 1, integer=True)}),
    },
    "crossover": {"uniform": Operator(uniform_crossover, {"swap_prob": Param(0.5, 0.0, 1.0)})},
    "mutation": {"flip": Operator(flip_mutation, {"rate": Param(0.1, 0.0, 1.0)})},
}
"""kind -> operator name -> Operator. Selection is called as ``(fitness, k, rng, **params)``,
crossover as ``(parent1, parent2, rng, **params)``, mutation as ``(genome, rng, **params)``."""

"""GA operators: exact results at pinned seeds, properties, and selection frequencies."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.stats import chisquare

from gaher.ga import operators as ops


def rng(seed: int) -> np.random.Generator:
    return np.random.default_rng(seed)


def bits(*values: int) -> np.ndarray:
    return np.array(values, dtype=np.uint8)


# --- exact cases ----------------------------------------------------------------------------
# default_rng(1).random(8) = [0.512 0.951 0.144 0.949 0.312 0.423 0.828 0.409]: positions
# 2, 4, 5, 7 are < 0.5, so exactly those bits swap.

def test_uniform_crossover_swaps_exactly_the_bits_whose_draw_is_below_half():
    zeros, ones = bits(0, 0, 0, 0, 0, 0, 0, 0), bits(1, 1, 1, 1, 1, 1, 1, 1)
    child1, child2 = ops.uniform_crossover(zeros, ones, rng(1), swap_prob=0.5)
    np.testing.assert_array_equal(child1, bits(0, 0, 1, 0, 1, 1, 0, 1))
    np.testing.assert_array_equal(child2, bits(1, 1, 0, 1, 0, 0, 1, 0))


def test_uniform_crossover_exact_children_of_mixed_parents():
    p1, p2 = bits(1, 0, 1, 1, 0, 0, 1, 0), bits(0, 1, 1, 0, 1, 0, 0, 1)
    child1, child2 = ops.uniform_crossover(p1, p2, rng(1), swap_prob=0.5)
    np.testing.assert_array_equal(child1, bits(1, 0, 1, 1, 1, 0, 1, 1))
    np.testing.assert_array_equal(child2, bits(0, 1, 1, 0, 0, 0, 0, 0))
    np.testing.assert_array_equal(p1, bits(1, 0, 1, 1, 0, 0, 1, 0))  # inputs untouched


# default_rng(3).random(10) = [0.086 0.237 0.801 0.582 0.094 0.433 0.479 0.160 0.735 0.114]

def test_flip_mutation_flips_exactly_the_bits_whose_draw_is_below_the_rate():
    genome = bits(1, 1, 1, 1, 0, 0, 0, 0, 1, 0)
    np.testing.assert_array_equal(ops.flip_mutation(genome, rng(3), rate=0.1),
                                  bits(0, 1, 1, 1, 1, 0, 0, 0, 1, 0))  # flips 0, 4
    np.testing.assert_array_equal(ops.flip_mutation(genome, rng(3), rate=0.3),
                                  bits(0, 0, 1, 1, 1, 0, 0, 1, 1, 1))  # flips 0, 1, 4, 7, 9
    np.testing.assert_array_equal(ops.flip_mutation(genome, rng(3), rate=0.0), genome)
    np.testing.assert_array_equal(ops.flip_mutation(genome, rng(3), rate=1.0), 1 - genome)


def test_linear_ranking_probabilities_follow_the_textbook_formula():
    # ranks (worst 0): 0.1 -> 0, 0.3 -> 1, 0.5 -> 2, 0.9 -> 3; s = 1.5, N = 4:
    # p_i = 0.5/4 + 2 i 0.5/12 = (3 + 2 i)/24 -> slots get 7, 3, 9, 5 twenty-fourths.
    p = ops.linear_ranking_probabilities(np.array([0.5, 0.1, 0.9, 0.3]), pressure=1.5)
    np.testing.assert_allclose(p, np.array([7, 3, 9, 5]) / 24)
    np.testing.assert_allclose(ops.linear_ranking_probabilities(np.array([3.0, 1.0, 2.0]), 1.0), [1 / 3] * 3)


def test_ranking_shares_ties_between_equal_fitness():
    fitness = np.array([0.2, 0.0, 0.0, 0.7, 0.0])
    np.testing.assert_array_equal(ops.ranks(fitness), [3.0, 1.0, 1.0, 4.0, 1.0])
    # s = 2, N = 5: p_i = i / 10
    np.testing.assert_allclose(ops.linear_ranking_probabilities(fitness, 2.0), np.array([3, 1, 1, 4, 1]) / 10)


def test_select_linear_ranking_inverts_the_cumulative_distribution():
    # cdf = [7, 10, 19, 24] / 24 = [0.292 0.417 0.792 1]; default_rng(7).random(6) =
    # [0.625 0.897 0.776 0.225 0.300 0.874] -> slots 2 3 2 0 1 3.
    picks = ops.select_linear_ranking(np.array([0.5, 0.1, 0.9, 0.3]), 6, rng(7), pressure=1.5)
    np.testing.assert_array_equal(picks, [2, 3, 2, 0, 1, 3])


def test_best_indices_orders_best_first_and_breaks_ties_by_index():
    np.testing.assert_array_equal(ops.best_indices(np.array([0.2, 0.5, 0.5, 0.1]), 3), [1, 2, 0])
    assert ops.best_indices(np.array([0.2, 0.5]), 0).size == 0


def test_random_genomes_are_fixed_by_the_generator():
    np.testing.assert_array_equal(ops.random_genomes(2, 5, rng(0)), [[0, 1, 1, 1, 1], [1, 0, 1, 0, 1]])


def test_selection_refuses_bad_input():
    with pytest.raises(ValueError, match="pressure"):
        ops.linear_ranking_probabilities(np.array([1.0, 2.0]), 2.5)
    with pytest.raises(ValueError, match="finite"):
        ops.ranks(np.array([1.0, np.nan]))


# --- properties -----------------------------------------------------------------------------

genome_pairs = st.integers(1, 80).flatmap(lambda n: st.tuples(
    st.lists(st.integers(0, 1), min_size=n, max_size=n),
    st.lists(st.integers(0, 1), min_size=n, max_size=n)))


@settings(max_examples=100, deadline=None)
@given(genome_pairs, st.integers(0, 2**32 - 1), st.floats(0.0, 1.0))
def test_crossover_children_take_each_bit_from_one_parent(pair, seed, swap_prob):
    p1, p2 = (np.array(p, dtype=np.uint8) for p in pair)
    c1, c2 = ops.uniform_crossover(p1, p2, rng(seed), swap_prob=swap_prob)
    from_parent = ((c1 == p1) & (c2 == p2)) | ((c1 == p2) & (c2 == p1))
    assert from_parent.all()


@settings(max_examples=100, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=1, max_size=40), st.integers(0, 50),
       st.integers(0, 2**32 - 1), st.floats(1.0, 2.0))
def test_ranking_selection_never_picks_outside_the_population(fitness, k, seed, pressure):
    picks = ops.select_linear_ranking(np.array(fitness), k, rng(seed), pressure=pressure)
    assert picks.shape == (k,)
    assert ((picks >= 0) & (picks < len(fitness))).all()
    p = ops.linear_ranking_probabilities(np.array(fitness), pressure)
    assert p.sum() == pytest.approx(1.0)
    assert (p[picks] > 0).all()  # s = 2 gives the worst p = 0: it is never picked


# --- frequencies ----------------------------------------------------------------------------

@pytest.mark.parametrize(("fitness", "pressure"), [
    ([0.3, 0.05, 0.9, 0.2, 0.6, 0.1], 1.5),
    ([0.0, 0.5, 0.0, 0.25, 0.0], 1.8),  # with ties
])
def test_ranking_selection_frequencies_match_the_formula(fitness, pressure):
    draws = 60_000
    picks = ops.select_linear_ranking(np.array(fitness), draws, rng(2019), pressure=pressure)
    observed = np.bincount(picks, minlength=len(fitness))
    expected = ops.linear_ranking_probabilities(np.array(fitness), pressure) * draws
    assert chisquare(observed, expected).pvalue > 0.01
    # ... and the test has the power to tell the ranking from uniform selection.
    uniform = np.full(len(fitness), draws / len(fitness))
    assert chisquare(observed, uniform).pvalue < 1e-6


# --- tournament selection and the registry --------------------------------------------------

def test_tournament_returns_the_fittest_of_each_drawn_group():
    fitness = np.array([0.5, 0.1, 0.9, 0.3, 0.7])
    aspirants = rng(4).integers(0, 5, size=(6, 3))  # the operator's one draw, replayed
    expected = [max(row, key=lambda i: fitness[i]) for row in aspirants]
    np.testing.assert_array_equal(ops.select_tournament(fitness, 6, rng(4), size=3), expected)
    # A tournament of one is uniform selection; one of many (with replacement) almost always the best.
    assert set(ops.select_tournament(fitness, 200, rng(5), size=1)) == {0, 1, 2, 3, 4}
    assert (ops.select_tournament(fitness, 200, rng(6), size=50) == 2).all()


def test_tournament_ties_win_by_draw_not_by_slot():
    picks = ops.select_tournament(np.zeros(4), 4000, rng(8), size=3)
    counts = np.bincount(picks, minlength=4)
    assert chisquare(counts).pvalue > 1e-3, counts


def test_every_registered_operator_takes_exactly_its_declared_parameters():
    """A registry entry whose declared parameters miss or add to its function's keywords would be
    refused or passed through wrongly at breeding time; calling each with its defaults finds it."""
    genome = bits(1, 0, 1, 1, 0, 0, 1, 0)
    for kind, operators in ops.REGISTRY.items():
        for name, op in operators.items():
            params = {p: spec.default for p, spec in op.params.items()}
            if kind == "selection":
                out = op.function(np.array([0.2, 0.4, 0.1]), 5, rng(0), **params)
                assert out.shape == (5,) and set(out) <= {0, 1, 2}, name
            elif kind == "crossover":
                assert len(op.function(genome, 1 - genome, rng(0), **params)) == 2, name
            else:
                assert op.function(genome, rng(0), **params).shape == genome.shape, name
            for spec in op.params.values():
                assert spec.admits(spec.default), (kind, name)

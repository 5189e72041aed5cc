"""The output layout formats and parses the same patterns: what the workflow writes, the analysis reads."""

import pytest

from gaher import layout


def test_run_directories_parse_back_to_their_wildcards():
    compare = layout.COMPARE_GA_RUN.format(task="FetchPush-v4", experiment="polyak_gamma", ga_seed=3, seed=101)
    assert layout.parse_run(f"results/x/{compare}", layout.COMPARE) == {
        "task": "FetchPush-v4", "variant": "polyak_gamma-ga3", "seed": "101"}
    sweep = layout.TAU_SWEEP_RUN.format(task="FetchReach-v4", polyak=layout.polyak_dir(0.5), seed=7)
    assert layout.parse_run(sweep, layout.TAU_SWEEP) == {"task": "FetchReach-v4", "polyak": "0.50", "seed": "7"}
    ga = layout.GA_RUN.format(experiment="all", task="FetchSlide-v4", ga_seed=12)
    assert layout.parse_ga_run(f"/abs/results dir/{ga}") == ("all", "FetchSlide-v4", 12)


def test_variants_are_parameter_sets_or_ga_runs():
    sets = ("original", "paper_table1")
    assert layout.parse_variant("paper_table1", sets) == ("paper_table1", None)
    assert layout.parse_variant(layout.ga_variant("polyak_gamma", 4), sets) == ("polyak_gamma", 4)
    with pytest.raises(layout.LayoutError, match="'paper_table2' is neither a parameter set"):
        layout.parse_variant("paper_table2", sets)


def test_a_path_outside_the_layout_is_named():
    with pytest.raises(layout.LayoutError, match="runs/elsewhere/x is not a compare run directory"):
        layout.parse_run("runs/elsewhere/x", layout.COMPARE)
    with pytest.raises(layout.LayoutError, match="not a GA run directory"):
        layout.parse_ga_run("ga/all/FetchReach-v4/gaX")

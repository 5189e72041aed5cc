"""Numbers published by others, shown beside ours: constants of the papers, never computed.

Keeping them here, with their citations, is what lets every other number in the tables and the
report come from a rule.
"""

from __future__ import annotations

PAPER_CITATION = (
    "Sehgal, La, Louis, Nguyen, \"Deep Reinforcement Learning using Genetic Algorithm for "
    "Parameter Optimization\", IRC 2019, arXiv:1905.04100"
)

PAPER_TABLE1: dict[str, tuple[float, float]] = {
    "gamma": (0.98, 0.88),
    "polyak": (0.95, 0.184),
    "q_lr": (0.001, 0.001),
    "pi_lr": (0.001, 0.001),
    "random_eps": (0.3, 0.055),
    "noise_eps": (0.2, 0.774),
}
"""Table 1 of PAPER_CITATION: parameter -> (original, GA-found). The paper's tau is baselines' polyak."""

FOLLOWUP_CITATION = (
    "Sehgal, Ward, La, Louis, \"GA-DRL: Genetic Algorithm-Based Function Optimizer in Deep "
    "Reinforcement Learning for Robotic Manipulation Tasks\", arXiv:2204.03656 "
    "(means over 10 runs, from the lab's results spreadsheet in its repository ga-drl-aubo)"
)

FOLLOWUP_EPOCHS: dict[str, tuple[float, float]] = {
    "FetchReach": (5, 3),
    "FetchPush": (27.6, 12.6),
    "FetchSlide": (43.8, 60),
    "FetchPickAndPlace": (60, 22.6),
    "DoorOpening": (47, 8),
}
"""FOLLOWUP_CITATION: task (without version) -> mean epochs to the threshold (default, GA-tuned)."""

FOLLOWUP_NOTES: dict[str, str] = {
    "FetchSlide": "the GA-tuned run never converged (reported as 60)",
    "FetchPickAndPlace": "the default runs never converged (reported as 60)",
    "DoorOpening": "a reach-to-handle task on an Aubo arm, not our door opening",
}
"""What the follow-up's numbers mean where they are not plain means of converged runs."""


def task_family(task: str) -> str:
    """'FetchPush-v4' -> 'FetchPush': the published numbers are keyed by task without version."""
    return task.split("-")[0]

BASELINES_CITATION = (
    "Plappert et al., \"Multi-Goal Reinforcement Learning: Challenging Robotics Environments and Request "
    "for Research\", arXiv:1802.09464 (2018), the HER results of OpenAI baselines"
)

BASELINES_REPORTS: dict[str, str] = {
    "FetchPush": "19 workers: about 20 epochs (about 1.9M env steps)",
    "FetchSlide": "19 workers: below 0.9 after 50 epochs",
}
"""BASELINES_CITATION, in words: task (without version) -> what baselines' DDPG+HER reaches with 19
MPI workers (epochs of 50 cycles, so 19 x 5,000 env steps each), shown beside the original set."""

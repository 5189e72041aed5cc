"""How far a GA study arm has got, also while its GA runs are unfinished (no best.json yet).

Per GA run and generation, then summed per GA run: the generation's epoch cap (racing), its
trainings that have finished out of those it plans (cache hits train nothing), how many of them
reached the threshold, and the env steps they ran (each one's last progress row, as
ga_progress.csv's env_steps_trained counts a finished GA run). Finished GA runs are better read
from the workflow's tables/ga_progress.csv, except for what that table leaves out: the env steps
the trainings' tests ran (every epoch's test, and every finer test of fitness env_steps: test
episodes x horizon) and their wall time (run.json's wall_s, which the machine's load inflates).

    python bench/ga_study_progress.py results/ga_study/race results/ga_study/plain
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

from gaher.layout import ga_training_dir
from gaher.records import read_json_object
from gaher.tasks import get_task


def test_env_steps(run: Path, record: dict) -> int:
    """Env steps of the training's tests: each test is n_test_rollouts batches of workers x
    rollout_batch_size episodes (gaher.trainer), one per epoch and one per row of fine_tests.csv."""
    cfg = record["config"]
    tests = record["epochs_run"]
    if (run / "fine_tests.csv").is_file():
        with (run / "fine_tests.csv").open(newline="") as handle:
            tests += len(list(csv.DictReader(handle)))
    episodes = cfg["n_test_rollouts"] * cfg["workers"] * cfg["rollout_batch_size"]
    return tests * episodes * get_task(cfg["task"]).horizon


def generation_rows(ga_dir: Path) -> list[dict[str, object]]:
    rows = []
    for population_file in sorted(ga_dir.glob("gen[0-9][0-9][0-9].json")):
        population = read_json_object(population_file)
        generation = population["generation"]
        planned = finished = reached = env_steps = test_steps = 0
        wall_s = 0.0
        for ind in population["individuals"]:
            if ind["evaluation"] != "train":
                continue
            planned += 1
            run = ga_dir / ga_training_dir(generation, ind["index"])
            if not (run / "run.json").is_file():
                continue
            finished += 1
            record = read_json_object(run / "run.json")
            reached += record.get("epochs_to_threshold") is not None
            test_steps += test_env_steps(run, record)
            wall_s += record["wall_s"]
            with (run / "progress.csv").open(newline="") as handle:
                progress = list(csv.DictReader(handle))
            env_steps += int(progress[-1]["env_steps"]) if progress else 0
        rows.append({"ga_run": ga_dir.name, "generation": generation, "epoch_cap": population.get("epoch_cap"),
                     "finished": finished, "planned": planned, "reached": reached, "env_steps": env_steps,
                     "test_env_steps": test_steps, "wall_s": wall_s})
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results_dirs", nargs="+", type=Path, help="an arm's results directory, one or more")
    parser.add_argument("--experiment", default="all")
    parser.add_argument("--task", default="FetchReach-v4")
    args = parser.parse_args()
    for results_dir in args.results_dirs:
        rows = [row for ga_dir in sorted((results_dir / "ga" / args.experiment / args.task).glob("ga*"))
                for row in generation_rows(ga_dir)]
        print(f"{results_dir}\n\n| GA run | generation | epoch cap | trainings | reached 0.85 | env steps "
              "| test env steps | wall s |")
        print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
        for row in rows:
            print(f"| {row['ga_run']} | {row['generation']} | {row['epoch_cap'] or 'none'} "
                  f"| {row['finished']} of {row['planned']} "
                  f"| {row['reached']} | {row['env_steps']:,} | {row['test_env_steps']:,} | {row['wall_s']:,.0f} |")
        print("\n| GA run | trainings | reached 0.85 | env steps | test env steps | wall s |")
        print("| --- | ---: | ---: | ---: | ---: | ---: |")
        for ga_run in dict.fromkeys(row["ga_run"] for row in rows):
            runs = [row for row in rows if row["ga_run"] == ga_run]
            print(f"| {ga_run} | {sum(row['finished'] for row in runs)} | {sum(row['reached'] for row in runs)} "
                  f"| {sum(row['env_steps'] for row in runs):,} | {sum(row['test_env_steps'] for row in runs):,} "
                  f"| {sum(row['wall_s'] for row in runs):,.0f} |")
        totals = {key: sum(row[key] for row in rows) for key in ("env_steps", "test_env_steps", "wall_s")}
        print(f"\ntotal env steps {totals['env_steps']:,}, test env steps {totals['test_env_steps']:,}, "
              f"wall s {totals['wall_s']:,.0f}\n")


if __name__ == "__main__":
    main()

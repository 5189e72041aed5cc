"""The genetic algorithm: a small pure library (encoding, operators, generations) and its CLI steps.

The workflow (:mod:`gaher.workflow_config`) plans with :func:`load_ga_config` and
:func:`evaluations_in_generation`; the steps are
``gaher ga init | evaluate | assess | breed | best | run`` (see docs/ga.md).
"""

from gaher.ga.config import (
    GAConfigError,
    evaluations_in_generation,
    load_ga_config,
    planned_trainings,
    validate_ga_config,
)
from gaher.ga.encoding import Encoding
from gaher.ga.population import GAError, assess, best_individual, breed, initial_population

__all__ = [
    "Encoding",
    "GAConfigError",
    "GAError",
    "assess",
    "best_individual",
    "breed",
    "evaluations_in_generation",
    "initial_population",
    "load_ga_config",
    "planned_trainings",
    "validate_ga_config",
]

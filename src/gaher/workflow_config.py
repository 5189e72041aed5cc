"""One-line checks of a workflow config against its JSON schema, before Snakemake's own validate().

Snakemake's validate() reports an unknown key with a dump of the whole schema, and JSON schema
counts 2.0 as an integer (so ``epochs: 2.0`` fails only inside the jobs). This check runs first and
stops at the first problem with one line that names the field: unknown keys (with the nearest
known one), wrong types, integral floats where an integer is meant, out-of-range values.
``gaher config FILE...`` runs the same check on config files, naming the file and line of a YAML
error, which Snakemake's own message does not.
"""

from __future__ import annotations

import difflib
import os
from pathlib import Path
from typing import Any

import jsonschema
import yaml


class ConfigFileError(ValueError):
    """A config file or value is unusable; the message names the file or the field."""


def load_yaml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """A YAML mapping from ``path``, or a ConfigFileError naming the file (and line)."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as err:
        raise ConfigFileError(f"{path}: cannot read: {err.strerror or err}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" line {mark.line + 1}, column {mark.column + 1}:" if mark is not None else ""
        problem = getattr(err, "problem", None) or str(err)
        raise ConfigFileError(f"{path}: not valid YAML:{where} {problem}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigFileError(f"{path}: a config file holds a mapping of keys, not a {type(data).__name__}")
    return data


def _strict_validator(schema: dict[str, Any]) -> jsonschema.protocols.Validator:
    base = jsonschema.Draft202012Validator
    # JSON schema's integer includes 2.0; a training option must be written 2.
    checker = base.TYPE_CHECKER.redefine(
        "integer", lambda _, value: isinstance(value, int) and not isinstance(value, bool))
    return jsonschema.validators.extend(base, type_checker=checker)(schema)


def _field(path: Any) -> str:
    parts = [f"[{p}]" if isinstance(p, int) else f".{p}" for p in path]
    return "".join(parts).lstrip(".") or "(top level)"


def _message(error: jsonschema.ValidationError) -> str:
    field = _field(error.absolute_path)
    if error.validator == "additionalProperties":
        known = sorted(error.schema.get("properties", {}))
        unknown = sorted(set(error.instance) - set(known))
        close = {u: difflib.get_close_matches(u, known, n=1) for u in unknown}
        hints = ", ".join(f"{u!r}" + (f" (did you mean {c[0]!r}?)" if c else "") for u, c in close.items())
        where = ": unknown top-level key" if field == "(top level)" else f" {field}: unknown key"
        return f"{where.lstrip()} {hints}; known: {', '.join(known)}"
    if error.validator == "type" and isinstance(error.instance, float) and "integer" in str(error.validator_value):
        return f"{field} = {error.instance!r} must be an integer (write {int(error.instance)}, not {error.instance})" \
            if float(error.instance).is_integer() else f"{field} = {error.instance!r} must be an integer"
    return f"{field} = {error.instance!r}: {error.message}"


def check_config(config: dict[str, Any], schema_path: str | os.PathLike[str]) -> None:
    """Raise ConfigFileError with one line for the first problem of ``config`` (None when valid)."""
    schema = load_yaml(schema_path)
    errors = sorted(_strict_validator(schema).iter_errors(config), key=lambda e: len(e.absolute_path))
    if errors:
        message = _message(errors[0])
        raise ConfigFileError(f"config{'' if message.startswith(':') else ' '}{message}")
    results_dir = config.get("results_dir")
    if isinstance(results_dir, str) and os.path.exists(results_dir) and not os.path.isdir(results_dir):
        raise ConfigFileError(f"config results_dir = {results_dir!r}: exists and is not a directory; "
                              "name a directory (it is created if missing)")


def merged(paths: list[str | os.PathLike[str]]) -> dict[str, Any]:
    """The config files merged as Snakemake merges --configfile: mappings key by key, the rest replaced."""
    def update(base: dict[str, Any], new: dict[str, Any]) -> None:
        for key, value in new.items():
            if isinstance(value, dict) and isinstance(base.get(key), dict):
                update(base[key], value)
            else:
                base[key] = value

    config: dict[str, Any] = {}
    for path in paths:
        update(config, load_yaml(path))
    return config

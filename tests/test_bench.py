"""fti bench: one run gives every rate and its ratio to the raw physics rate of that run."""

import json

import pytest

from fti.bench import format_report, measure
from fti_env.validation import ConfigError


def test_measure_reports_rates_and_their_ratios():
    r = measure(n_steps=40, repeats=1, num_envs=[1, 3], nthread=1)
    json.dumps(r, allow_nan=False)
    raw = r["raw_physics_steps_per_s"]
    assert raw > 0 and set(r["vector_env_steps_per_s"]) == {"1", "3"}
    assert r["ratio_env"] == r["env_steps_per_s"] / raw
    for n, rate in r["vector_env_steps_per_s"].items():
        assert r["ratio_vector_env"][n] == rate / raw
    assert r["best_vector_ratio"] == max(r["ratio_vector_env"].values())
    assert "vector env,    3 sub-envs" in format_report(r)


@pytest.mark.parametrize("kwargs, field", [({"num_envs": [0]}, "num_envs"), ({"num_envs": []}, "num_envs"),
                                           ({"nthread": 0}, "threads"), ({"repeats": 0}, "repeats")])
def test_bad_input(kwargs, field):
    with pytest.raises(ConfigError, match=field):
        measure(**kwargs)

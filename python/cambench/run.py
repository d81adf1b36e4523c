"""cambench.run: `cambench run` from Python, with built-in spec strings and Python policies side by side."""

import os

from . import _native
from .envs import whole_number
from .policies import add_policy, load_class


def _seed_range(seeds):
    if isinstance(seeds, range):
        if len(seeds) == 0 or seeds.step != 1:
            raise ValueError("seeds: a non-empty range with step 1 is expected")
        return seeds.start, seeds.stop - 1
    if isinstance(seeds, tuple) and len(seeds) == 2:
        first, last = seeds
    else:
        first = last = seeds
    # The seeds `cambench run --seeds` reads back from the folder's record: [0, 2^63 - 1].
    first = whole_number(first, "seeds: the first seed", high=2**63 - 1)
    last = whole_number(last, "seeds: the last seed", high=2**63 - 1)
    if last < first:
        raise ValueError("seeds: the last seed is before the first")
    return first, last


def run(bank, policies, out, seeds=0, preset="paper", env=None, threads=1, timings=True, progress=False,
        plugins=()):
    """Runs policies on a bank over seeds into the folder `out`, as `cambench run` does: the same
    episodes.csv, summary.csv, pairwise.csv and provenance.json, the same pairing (every policy sees
    the same noise on a (scenario, seed)), and an interrupted run resumes with the same call.

    bank: a bank file's path or a cambench.Bank. policies: spec strings ("noop", "threshold(pc=1e-3)"),
    Python policies (classes, factories or instances; cambench.policies) and Python classes by name
    with their parameters ("mymodule:MyPolicy(k=1)", as --python-policy). seeds: an int, (first,
    last) both included, or a range. env: {key: value} as --env. Returns {"episodes", "resumed",
    "errors", "report"} (report: the run's full report, as `cambench run` prints it). Ctrl-C stops the run after the (scenario, seed) being finished (KeyboardInterrupt); the rows
    so far are kept and the same call resumes."""
    if isinstance(policies, (str, bytes)) or not hasattr(policies, "__iter__"):
        raise TypeError("policies: a list of spec strings and Python policies is expected")
    policies = list(policies)
    if not policies:
        raise ValueError("policies: at least one policy is needed")
    threads = whole_number(threads, "threads", 1, 256)
    first, last = _seed_range(seeds)
    registry = _native.Registry()
    for p in plugins:
        registry.load_plugin(os.fspath(p))
    specs = []
    for p in policies:
        if isinstance(p, str) and ":" in p.partition("(")[0]:  # module:Class(...), as --python-policy
            specs.append(_python_spec(registry, p))
        else:
            specs.append(p if isinstance(p, str) else add_policy(registry, p))
    if isinstance(bank, _native.Bank):
        bank_path, bank_text = f"<{bank.name}>", bank.text()
    elif isinstance(bank, str) or hasattr(bank, "__fspath__"):
        bank_path, bank_text = os.fspath(bank), None
    else:
        raise TypeError("bank: a path or a cambench.Bank is expected")
    if not isinstance(out, str) and not hasattr(out, "__fspath__"):
        raise TypeError("out: a folder path is expected")
    env = dict(env or {})
    command = (f"cambench.run(bank={bank_path!r}, policies={specs!r}, seeds={first}:{last}, preset={preset!r}, "
               f"env={env!r}, threads={threads})")
    return _native._run(bank_path, bank_text, specs, first, last, os.fspath(out), preset, env, int(threads),
                        bool(timings), bool(progress), [os.fspath(p) for p in plugins], registry, command)


def _python_spec(registry, text):
    head, paren, rest = text.partition("(")
    return add_policy(registry, load_class(head.strip())) + (paren + rest if paren else "")

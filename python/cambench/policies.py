"""Python policies in the benchmark: an object with reset(info) and act(observation), run by the same
C++ runner as the built-in policies, and held to the same conformance checks.

A policy is given as a class (instantiated for every episode, with its `parameters` as keyword
arguments), as a zero-argument factory, or as an instance (deep-copied for every episode, so that
nothing carries over between episodes, as with C++ policies). Optional attributes:

    name        its name in spec strings and in episodes.csv (default: module.Class)
    parameters  {name: default} or {name: (default, doc)}: spec parameters; the default's type
                (float, int, str) is the parameter's (number, integer, string)
    needs       what the observation must carry: any of "predictions", "features", "truth"
    describe()  what decides its behaviour beyond its spec (for instance a weights file's hash),
                recorded in the run's fingerprint beside its module file's hash

act returns an int (an action of the paper's 625-action grid) or 4 numbers (dv_R, dv_T, dv_N in
m/s in the environment's dv frame, wait in s: 0 = one base step, < 0 = no further decision).
"""

import copy
import importlib
import importlib.util
import inspect
import os
import sys

import numpy as np

from . import _native

_TYPES = {float: "number", int: "integer", str: "string"}


def _spec_text(value):
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _parameters(cls):
    """[(name, type, default as written, doc)] from a class's `parameters`."""
    out = []
    for key, value in dict(getattr(cls, "parameters", None) or {}).items():
        default, doc = value if isinstance(value, tuple) else (value, "")
        if isinstance(default, bool) or type(default) not in _TYPES:
            raise TypeError(f"policy parameter '{key}': the default must be a float, int or str, got {default!r}")
        out.append((key, _TYPES[type(default)], _spec_text(default), doc))
    return out


def _source_hash(obj):
    """'python FILE fnv1a64 HASH' of the module that defines obj's class (or obj itself)."""
    cls = obj if inspect.isclass(obj) or inspect.isfunction(obj) else type(obj)
    try:
        path = inspect.getsourcefile(cls) or inspect.getfile(cls)
        with open(path, "rb") as f:
            digest = _native.fnv1a64_hex(f.read())
        return f"python {os.path.basename(path)} fnv1a64 {digest}"
    except (TypeError, OSError):
        return f"python {cls.__module__} (no source file)"


def _check_name(name):
    try:
        parsed, params = _native.parse_spec(name)
    except ValueError:
        parsed, params = None, None
    if parsed != name or params:
        raise ValueError(f"policy name {name!r}: letters, digits, '_', '-' and '.' only")
    return name


def add_policy(registry, policy, name=None):
    """Registers a Python policy (class, factory or instance) in a cambench.Registry; returns its name.

    The policy is built once here, so that a policy that cannot be built or has no reset/act fails
    before a run starts."""
    if inspect.isclass(policy):
        factory, params = policy, _parameters(policy)
        default_name = f"{policy.__module__}.{policy.__qualname__}"
        describe_of = policy
    elif callable(policy) and not hasattr(policy, "act"):
        factory, params = (lambda **kw: policy()), []
        default_name = f"{policy.__module__}.{getattr(policy, '__qualname__', 'factory')}"
        describe_of = policy
    elif hasattr(policy, "act"):
        template = policy
        factory, params = (lambda **kw: copy.deepcopy(template)), []
        default_name = f"{type(policy).__module__}.{type(policy).__qualname__}"
        describe_of = policy
    else:
        raise TypeError(f"a policy is a class, a factory or an object with reset() and act(), got {policy!r}")
    name = _check_name(name or getattr(policy, "name", None) or default_name.replace("<", "").replace(">", ""))
    if name in registry:
        raise ValueError(f"policy name '{name}' is taken: give the Python policy another `name`")
    details = _source_hash(describe_of)
    defaults = {p[0]: _typed(p[1], p[2]) for p in params}
    sample = factory(**defaults)
    for method in ("reset", "act"):
        if not callable(getattr(sample, method, None)):
            raise TypeError(f"python policy '{name}': has no method {method}() (a policy has reset(info) and act(observation))")
    if callable(getattr(sample, "describe", None)):
        details += "; " + str(sample.describe())
    doc = (inspect.getdoc(policy if inspect.isclass(policy) else type(policy)) or "a Python policy").split("\n")[0]
    registry._add_python(name, doc, params, factory, details)
    return name


def _typed(kind, text):
    return float(text) if kind == "number" else int(text) if kind == "integer" else text


def load_class(target, base_dir=""):
    """module:Class or path/to/file.py:Class -> the class (or factory). ImportError/AttributeError name
    what was not found."""
    if ":" not in target:
        raise ValueError(f"{target!r}: module:Class is expected (a module name or a .py file, a colon, a class)")
    where, attr = target.rsplit(":", 1)
    if where.endswith(".py"):
        path = where if os.path.isabs(where) or not base_dir else os.path.join(base_dir, where)
        if not os.path.isfile(path):
            raise ImportError(f"{path}: no such file")
        name = "_cambench_policy_" + os.path.splitext(os.path.basename(path))[0]
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    else:
        if base_dir and base_dir not in sys.path:
            sys.path.insert(0, base_dir)
        if "" not in sys.path and os.getcwd() not in sys.path:
            sys.path.insert(0, os.getcwd())
        module = importlib.import_module(where)
    try:
        return getattr(module, attr)
    except AttributeError:
        raise AttributeError(f"module {module.__name__!r} has no {attr!r}") from None


def _load_cli_policies(specs, base_dir):
    """`run --python-policy module:Class(key=value,...)`: (Registry, [spec, ...])."""
    registry = _native.Registry()
    out = []
    for text in specs:
        head, paren, rest = text.partition("(")
        out.append(add_policy(registry, load_class(head.strip(), base_dir)) + (paren + rest if paren else ""))
    return registry, out


def check_policy(policy, name=None):
    """The conformance checks of C++ policies (cambench/policies/conformance.h), for a Python policy:
    {check: [problem, ...]}; every list empty when it conforms. policy may also be a spec string."""
    registry = _native.Registry()
    spec = policy if isinstance(policy, str) else add_policy(registry, policy, name)
    return dict(_native._check_policy(registry, spec))


class Noop:
    """Never maneuvers: the Python port of the built-in noop (the same rows, tested)."""

    name = "py-noop"
    parameters = {"wait_days": (0.01, "time between decisions (0: one base step; < 0: a single decision)")}

    def __init__(self, wait_days=0.01):
        self.wait_s = wait_days * 86400.0

    def reset(self, info):
        pass

    def act(self, observation):
        return (0.0, 0.0, 0.0, self.wait_s)


class Threshold:
    """Burns dv along a direction when a predicted Pc ahead exceeds pc within lead_hours: the Python
    port of the built-in threshold (the same rows, tested)."""

    name = "py-threshold"
    parameters = {"pc": 1e-4, "dv": 0.1, "direction": "T", "lead_hours": 12.0, "max_burns": 2, "wait_days": 0.02}
    needs = ("predictions",)
    _AXES = {"R": (1.0, 0.0, 0.0), "T": (0.0, 1.0, 0.0), "N": (0.0, 0.0, 1.0),
             "-R": (-1.0, 0.0, 0.0), "-T": (0.0, -1.0, 0.0), "-N": (0.0, 0.0, -1.0)}

    def __init__(self, pc=1e-4, dv=0.1, direction="T", lead_hours=12.0, max_burns=2, wait_days=0.02):
        if direction not in self._AXES:
            raise ValueError(f"direction must be one of {', '.join(self._AXES)}")
        self.pc, self.dv, self.max_burns = pc, dv, max_burns
        self.direction = np.array(self._AXES[direction])
        self.lead_s, self.wait_s = lead_hours * 3600.0, wait_days * 86400.0

    def reset(self, info):
        self.burns = 0
        self.inertial = info.dv_frame == "inertial"

    def act(self, obs):
        idle = (0.0, 0.0, 0.0, self.wait_s)
        if self.burns >= self.max_burns or obs.fuel_left_mps < self.dv:
            return idle
        t = obs.time_s
        if not any(c.found and c.pc > self.pc and c.tca_s > t and c.tca_s - t <= self.lead_s for c in obs.predictions):
            return idle
        direction = _native.rtn_to_inertial(self.direction, obs.protected_state) if self.inertial else self.direction
        self.burns += 1
        return (*(self.dv * direction), self.wait_s)

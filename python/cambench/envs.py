"""CamEnv and VectorEnv: the CAM episode with Gymnasium's API, stepped by the C++ environment.

What ends an episode: the window's end. The step that reaches it scores every closest approach up
to the end plus the screening margin (and, with `max_decisions`, the last decision coasts there), so
the return is complete and nothing follows: `terminated` is True and a TD learner bootstraps with 0.
CamEnv never truncates (`truncated` is always False); a time limit added by a wrapper (gymnasium's
TimeLimit) truncates, and then the learner bootstraps from the observation returned.
"""

import numpy as np

from . import _native
from .spaces import GYMNASIUM, Box, Discrete, MultiDiscrete

if GYMNASIUM:  # pragma: no cover - depends on the machine
    import gymnasium

    _EnvBase = gymnasium.Env
else:
    _EnvBase = object

_ACTIONS = ("discrete", "continuous")
_RESET_OPTIONS = ("scenario", "noise_seed", "benchmark_seed")


def as_bank(bank):
    """A Bank from a Bank, a path or a list of Scenarios."""
    if isinstance(bank, _native.Bank):
        return bank
    if isinstance(bank, (list, tuple)):
        return _native.Bank(list(bank))
    if isinstance(bank, str) or hasattr(bank, "__fspath__"):
        return _native.load_bank(bank)
    raise TypeError(f"bank: a cambench.Bank, a path or a list of Scenarios is expected, got {type(bank).__name__}")


def is_integer(value):
    """An int or a numpy integer, not a bool."""
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def whole_number(value, name, low=0, high=2**64 - 1):
    """value as an int in [low, high], or a ValueError naming it."""
    if not is_integer(value) or not low <= value <= high:
        raise ValueError(f"{name} must be an int in [{low}, {high}], got {value!r}")
    return int(value)


def _np_random(seed):
    """gymnasium.utils.seeding.np_random: a PCG64 generator from SeedSequence(seed), and the seed used."""
    if seed is not None:
        seed = whole_number(seed, "seed", high=2**128 - 1)
    sequence = np.random.SeedSequence(seed)
    return np.random.Generator(np.random.PCG64(sequence)), sequence.entropy


def _action_mode(actions):
    if actions not in _ACTIONS:
        raise ValueError(f"actions must be one of {', '.join(_ACTIONS)}, got {actions!r}")
    return actions == "discrete"


def _continuous_space(bank, shape_prefix=()):
    """dv_R, dv_T, dv_N within the largest fuel budget of the bank, and a wait up to its longest window
    (a negative wait: no further decision)."""
    fuel = max(s.objects[0]["fuel_mps"] for s in bank)
    window = max(s.duration_s for s in bank)
    low = np.broadcast_to(np.array([-fuel, -fuel, -fuel, -1.0]), shape_prefix + (4,))
    high = np.broadcast_to(np.array([fuel, fuel, fuel, window]), shape_prefix + (4,))
    return Box(low, high, shape_prefix + (4,), np.float64)


class CamEnv(_EnvBase):
    """One CAM episode at a time on a bank of scenarios (docs/python.md).

    bank: a cambench.Bank, a bank file's path or a list of Scenarios. preset, env: as `cambench run
    --preset --env key=value` (env values may be str, numbers or bools). actions: "discrete" (an int
    of the paper's 625-action grid) or "continuous" (dv_R, dv_T, dv_N in m/s in the environment's dv
    frame, and the wait to the next decision in s: 0 = one base step, < 0 = no further decision).

    Observations are the design §9 learning features (float64, feature_count of them). info carries
    the step's duration, whether it burned, the predicted Pc per debris and its maximum, the fuel
    left, and at the episode's end its outcome (Pc, delta-v, deviations, thresholds met).
    """

    metadata = {"render_modes": []}
    render_mode = None
    spec = None

    def __init__(self, bank, preset="paper", env=None, actions="discrete"):
        self.bank = as_bank(bank)
        if len(self.bank) == 0:
            raise ValueError(f"{self.bank.name}: the bank holds no scenario")
        self.preset = preset
        self._index_actions = _action_mode(actions)
        self._env = _native._Env(self.bank, preset, dict(env or {}))
        self.observation_space = Box(-np.inf, np.inf, (self._env.feature_count,), np.float64)
        self.action_space = Discrete(625) if self._index_actions else _continuous_space(self.bank)
        self._np_random = None
        self._np_random_seed = None
        self._closed = False

    @property
    def np_random(self):
        """The environment's generator (scenario and noise draws), seeded by reset(seed=...)."""
        if self._np_random is None:
            self._np_random, self._np_random_seed = _np_random(None)
        return self._np_random

    @np_random.setter
    def np_random(self, value):
        self._np_random = value

    @property
    def np_random_seed(self):
        return self._np_random_seed

    @property
    def options(self):
        """Every environment key with its value, as `cambench run` records them."""
        return dict(self._env.options)

    def reset(self, *, seed=None, options=None):
        """Starts an episode: (observation, info).

        seed re-seeds np_random. options may give "scenario" (a position or an id; else drawn
        uniformly), and either "noise_seed" (the observation noise's seed; else drawn) or
        "benchmark_seed" (the noise `cambench run --seeds` shows for that scenario and seed)."""
        self._check_open()
        if seed is not None:
            self._np_random, self._np_random_seed = _np_random(seed)
        options = {} if options is None else dict(options)
        unknown = sorted(set(options) - set(_RESET_OPTIONS))
        if unknown:
            raise ValueError(f"reset options: unknown {', '.join(map(repr, unknown))} (valid: {', '.join(_RESET_OPTIONS)})")
        if "noise_seed" in options and "benchmark_seed" in options:
            raise ValueError("reset options: give noise_seed or benchmark_seed, not both")
        if "scenario" in options:
            index = self.bank.index(options["scenario"]) if isinstance(options["scenario"], str) else options["scenario"]
            if not is_integer(index):
                raise TypeError("reset options: scenario is a position (int) or an id (str)")
            if not 0 <= index < len(self.bank):
                raise IndexError(f"reset options: scenario {index} is outside the bank (0..{len(self.bank) - 1})")
        else:
            index = int(self.np_random.integers(len(self.bank)))
        if "benchmark_seed" in options:
            seed = whole_number(options["benchmark_seed"], "reset options: benchmark_seed")
            noise = _native.episode_seeds(self.bank[int(index)].id, seed)[0]
        elif "noise_seed" in options:
            noise = whole_number(options["noise_seed"], "reset options: noise_seed")
        else:
            noise = int(self.np_random.integers(0, 2**63))
        return self._env.reset(int(index), noise)

    def step(self, action):
        """(observation, reward, terminated, truncated, info)."""
        self._check_open()
        return self._env.step(action, self._index_actions)

    def observation(self):
        """The current observation in full (states, covariances, predictions; cambench.Observation)."""
        if not self._env.started:
            raise ValueError("observation() before reset()")
        return self._env.observation()

    @property
    def scenario(self):
        """The scenario of the current episode."""
        if not self._env.started:
            raise ValueError("no episode yet: call reset()")
        return self.bank[self._env.scenario_index]

    @property
    def unwrapped(self):
        return self

    def render(self):
        return None

    def close(self):
        self._closed = True

    def _check_open(self):
        if self._closed:
            raise ValueError("the environment is closed")

    def __repr__(self):
        return f"<cambench.CamEnv {self.bank.name}, preset {self.preset}>"


class VectorEnv:
    """n CamEnvs stepped together on `threads` C++ threads, with batched arrays.

    Gymnasium's next-step autoreset: a sub-environment that ends at step t (terminated[i]) is reset at
    step t + 1, where its action is ignored and it returns its first observation with reward 0
    (info["reset"][i] is True). Its episode's outcome is in info["outcome_*"] at step t, masked by
    info["_outcome_*"]. Scenarios and noise are drawn from per-environment streams of reset's seed, so
    the arrays do not depend on the thread count.
    """

    metadata = {"autoreset_mode": "next_step", "render_modes": []}

    def __init__(self, n, bank, preset="paper", env=None, actions="discrete", threads=1):
        if not is_integer(n):
            raise TypeError("n: an int is expected")
        self.bank = as_bank(bank)
        if len(self.bank) == 0:
            raise ValueError(f"{self.bank.name}: the bank holds no scenario")
        self._index_actions = _action_mode(actions)
        self._vec = _native._VectorEnv(self.bank, preset, dict(env or {}), int(n), int(threads), self._index_actions)
        self.num_envs = int(n)
        self.threads = int(threads)
        features = self._vec.feature_count
        self.single_observation_space = Box(-np.inf, np.inf, (features,), np.float64)
        self.observation_space = Box(-np.inf, np.inf, (self.num_envs, features), np.float64)
        if self._index_actions:
            self.single_action_space = Discrete(625)
            self.action_space = MultiDiscrete(np.full(self.num_envs, 625))
        else:
            self.single_action_space = _continuous_space(self.bank)
            self.action_space = _continuous_space(self.bank, (self.num_envs,))
        self._closed = False

    def reset(self, *, seed=None, options=None):
        """(observations (n, features), infos). seed: an int, or None for fresh entropy."""
        self._check_open()
        if options is not None:
            raise ValueError("VectorEnv.reset takes no options (scenarios are drawn); use CamEnv to pick one")
        if seed is None:
            seed = int(np.random.SeedSequence().entropy) % 2**64
        return self._vec.reset(whole_number(seed, "seed"))

    def step(self, actions):
        """(observations, rewards, terminated, truncated, infos), each over the n environments."""
        self._check_open()
        return self._vec.step(np.asarray(actions))

    def close(self):
        self._closed = True

    def _check_open(self):
        if self._closed:
            raise ValueError("the environment is closed")

    def __len__(self):
        return self.num_envs

    def __repr__(self):
        return f"<cambench.VectorEnv {self.num_envs} x {self.bank.name} on {self.threads} thread(s)>"

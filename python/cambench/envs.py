"""CamEnv and VectorEnv: the CAM episode with Gymnasium's API, stepped by the C++ environment.

What ends an episode: the window's end. The step that reaches it scores every closest approach up
to the end plus the screening margin (and, with `max_decisions`, the last decision coasts there), so
the return is complete and nothing follows: `terminated` is True and a TD learner bootstraps with 0.
CamEnv never truncates (`truncated` is always False); a time limit added by a wrapper (gymnasium's
TimeLimit) truncates, and then the learner bootstraps from the observation returned.
"""

import numpy as np

from . import _native, render
from .spaces import GYMNASIUM, Box, Discrete, MultiDiscrete

if GYMNASIUM:  # pragma: no cover - depends on the machine
    import gymnasium
    import gymnasium.vector

    _EnvBase = gymnasium.Env
    _VectorEnvBase = gymnasium.vector.VectorEnv
else:
    _EnvBase = object
    _VectorEnvBase = object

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


def _dtype_of(dtype):
    dtype = np.dtype(dtype)
    if dtype not in (np.float32, np.float64):
        raise ValueError(f"dtype must be float32 or float64, got {dtype}")
    return dtype


def _observation_space(bounds, dtype, shape_prefix=()):
    """The features' box: the clips and ranges of design §9 (Environment::feature_bounds)."""
    low, high = (np.broadcast_to(np.asarray(b, dtype=dtype), shape_prefix + b.shape) for b in bounds)
    return Box(low, high, shape_prefix + bounds[0].shape, dtype)


class _ContinuousActions:
    """The normalised continuous action, a in [-1, 1]^4, and the step it stands for.

    dv_R, dv_T, dv_N = a[0:3] * max_dv_mps (in the environment's dv frame); the wait to the next
    decision is base_step * (longest / base_step) ** ((a[3] + 1) / 2), from one base step at -1 to the
    bank's longest window at +1, evenly in its logarithm: every action of the box is a valid step."""

    def __init__(self, bank, options, max_dv_mps):
        if not (isinstance(max_dv_mps, (int, float, np.floating)) and 0 < float(max_dv_mps) <= 1000):
            raise ValueError(f"max_dv_mps must be a number in (0, 1000], got {max_dv_mps!r}")
        self.max_dv_mps = float(max_dv_mps)
        self.base_step_s = float(options["base_step_s"])
        self.longest_s = max(self.base_step_s, max(s.duration_s for s in bank))

    def space(self, shape_prefix=()):
        return Box(-1.0, 1.0, shape_prefix + (4,), np.float32)

    def native(self, action, shape_prefix=()):
        """(..., 4) normalised -> (..., 4) as the C++ step takes them (m/s and s)."""
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError):
            raise TypeError(f"action: numbers in [-1, 1] are expected (normalised dv_R, dv_T, dv_N, wait), got {action!r}") from None
        if a.ndim == 0:
            raise TypeError(f"action: 4 numbers in [-1, 1] are expected, got {action!r}")
        if a.shape != shape_prefix + (4,):
            raise ValueError(f"action: shape {shape_prefix + (4,)} is expected (normalised dv_R, dv_T, dv_N, wait), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError("action: not finite")
        # float32 rounding of a clipped value may pass 1 by an ulp; anything further is a mistake.
        if np.any(np.abs(a) > 1.0 + 1e-6):
            raise ValueError(f"action: every component must be in [-1, 1] (the normalised space), got {a.tolist()}")
        a = np.clip(a, -1.0, 1.0)
        out = np.empty_like(a)
        out[..., :3] = a[..., :3] * self.max_dv_mps
        out[..., 3] = self.base_step_s * (self.longest_s / self.base_step_s) ** ((a[..., 3] + 1.0) / 2.0)
        return out


def _discrete_index(action):
    """An int of the grid from an int, a numpy integer, or a 0-d or 1-element integer array."""
    if isinstance(action, np.ndarray) and action.size == 1 and action.dtype.kind in "iu":
        return int(action.reshape(()))
    return action


class CamEnv(_EnvBase):
    """One CAM episode at a time on a bank of scenarios (docs/python.md).

    bank: a cambench.Bank, a bank file's path or a list of Scenarios. preset, env: as `cambench run
    --preset --env key=value` (env values may be str, numbers or bools). actions: "discrete" (an int
    of the paper's 625-action grid; numpy integers and 0-d or 1-element integer arrays too) or
    "continuous" (Box(-1, 1, (4,), float32): dv_R, dv_T, dv_N = a[0:3] * max_dv_mps in the
    environment's dv frame, and a wait from one base step at a[3] = -1 to the bank's longest window
    at +1, evenly in its logarithm; docs/python.md).

    Observations are the design §9 learning features (feature_count of them, `dtype` float64 or
    float32), within observation_space's bounds. info carries the step's duration, whether it burned,
    the predicted Pc of each feature slot's encounter and its debris (-1: empty slot), the largest Pc
    ahead, the fuel left, and at the episode's end its outcome (Pc, delta-v, deviations, thresholds met).
    """

    metadata = {"render_modes": ["ansi", "rgb_array"], "render_fps": 4}
    spec = None

    def __init__(self, bank, preset="paper", env=None, actions="discrete", dtype=np.float64, max_dv_mps=0.1,
                 render_mode=None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}")
        self.render_mode = render_mode
        self._last_line = None
        self.bank = as_bank(bank)
        if len(self.bank) == 0:
            raise ValueError(f"{self.bank.name}: the bank holds no scenario")
        self.preset = preset
        self._env_overrides = dict(env or {})
        self._actions = actions
        self._index_actions = _action_mode(actions)
        self._dtype = _dtype_of(dtype)
        self._env = _native._Env(self.bank, preset, self._env_overrides)
        self.observation_space = _observation_space(self._env.feature_bounds, self._dtype)
        if self._index_actions:
            self._continuous = None
            self.action_space = Discrete(625)
        else:
            self._continuous = _ContinuousActions(self.bank, dict(self._env.options), max_dv_mps)
            self.action_space = self._continuous.space()
        self._max_dv_mps = max_dv_mps
        self._np_random = None
        self._np_random_seed = None
        self._episode_start = None  # (scenario index, noise seed) of the last reset
        self._closed = False

    # Pickled by what made it and where its last episode started: an unpickled copy (deepcopy,
    # AsyncVectorEnv with spawn, SubprocVecEnv) is at the start of that episode, with the same
    # generator state, or not yet reset if the original was not.
    def __getstate__(self):
        return {
            "bank": self.bank, "preset": self.preset, "env": self._env_overrides, "actions": self._actions,
            "dtype": self._dtype.str, "max_dv_mps": self._max_dv_mps, "episode_start": self._episode_start,
            "np_random": None if self._np_random is None else self._np_random.bit_generator.state,
            "np_random_seed": self._np_random_seed, "closed": self._closed, "render_mode": self.render_mode,
        }

    def __setstate__(self, state):
        self.__init__(state["bank"], state["preset"], state["env"], state["actions"], np.dtype(state["dtype"]),
                      state["max_dv_mps"], state["render_mode"])
        if state["np_random"] is not None:
            self._np_random = np.random.Generator(np.random.PCG64())
            self._np_random.bit_generator.state = state["np_random"]
        self._np_random_seed = state["np_random_seed"]
        if state["episode_start"] is not None:
            self._start(*state["episode_start"])
        self._closed = state["closed"]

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
        return self._start(int(index), noise)

    def _start(self, index, noise):
        self._episode_start = (index, noise)
        obs, info = self._env.reset(index, noise)
        self._describe(info)
        return obs.astype(self._dtype, copy=False), info

    def step(self, action):
        """(observation, reward, terminated, truncated, info)."""
        self._check_open()
        if self._index_actions:
            obs, reward, terminated, truncated, info = self._env.step(_discrete_index(action), True, False)
        else:
            obs, reward, terminated, truncated, info = self._env.step(self._continuous.native(action), False, True)
        self._describe(info, reward)
        return obs.astype(self._dtype, copy=False), reward, terminated, truncated, info

    def step_native(self, action):
        """step() with an action in the C++ environment's units, whatever the action space: an int of the
        grid, or dv_R, dv_T, dv_N [m/s] and the wait [s] (0: one base step, < 0: no further decision), as
        cambench.policies return them."""
        self._check_open()
        obs, reward, terminated, truncated, info = self._env.step(_discrete_index(action), True, True)
        self._describe(info, reward)
        return obs.astype(self._dtype, copy=False), reward, terminated, truncated, info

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
        """With render_mode="ansi": a line on the last reset or step (time, decision, fuel, the largest Pc
        ahead, the burn and reward). With "rgb_array": a (400, 400, 3) uint8 picture of the encounter
        plane of the most dangerous conjunction predicted now (cambench/render.py says what it shows).
        None without a render_mode."""
        if self.render_mode is None:
            return None
        if self._last_line is None:
            raise ValueError("render() before reset()")
        if self.render_mode == "ansi":
            return self._last_line
        conjunction = render.most_dangerous(self._env.observation().predictions)
        if conjunction is None:
            return render.encounter_plane_image(None, 0.0)
        return render.encounter_plane_image(conjunction.encounter_plane, conjunction.pc)

    def _describe(self, info, reward=None):
        line = (f"{info['scenario_id']} t={info['time_s']:.1f} s decision {info['decision']} "
                f"fuel {info['fuel_left_mps']:.4g} m/s pc_max {info['predicted_pc_max']:.3g}")
        if reward is not None:
            line += f" burned {'yes' if info['burned'] else 'no'} reward {reward:.6g}"
        if "outcome" in info:
            line += f" | end: return {info['outcome']['return']:.6g}, pc_total {info['outcome']['pc_total']:.3g}"
        self._last_line = line + "\n"

    def close(self):
        self._closed = True

    def _check_open(self):
        if self._closed:
            raise ValueError("the environment is closed")

    def __repr__(self):
        return f"<cambench.CamEnv {self.bank.name}, preset {self.preset}>"


class _NativeBatch:
    """What VectorEnv and cambench.sb3.VecEnv share: the C++ EnvironmentBatch (next-step or same-step
    autoreset) with CamEnv's spaces, the seeds and chosen starts of a reset, and the scenario each
    environment plays."""

    def __init__(self, n, bank, preset, env, actions, threads, dtype, max_dv_mps, same_step):
        if not is_integer(n):
            raise TypeError("n: an int is expected")
        self.bank = as_bank(bank)
        if len(self.bank) == 0:
            raise ValueError(f"{self.bank.name}: the bank holds no scenario")
        self.preset = preset
        self.options = dict(_native.environment_options(preset, dict(env or {})))
        self.num_envs = int(n)
        self.threads = int(threads)
        self.dtype = _dtype_of(dtype)
        index_actions = _action_mode(actions)
        self.native = _native._VectorEnv(self.bank, preset, dict(env or {}), self.num_envs, self.threads,
                                         index_actions, same_step)
        self.continuous = None if index_actions else _ContinuousActions(self.bank, self.options, max_dv_mps)
        self.single_action_space = Discrete(625) if index_actions else self.continuous.space()
        self.scenario_index = np.zeros(self.num_envs, dtype=np.int64)

    def observation_space(self, shape_prefix=()):
        return _observation_space(self.native.feature_bounds, self.dtype, shape_prefix)

    def per_env(self, value, name):
        if isinstance(value, (list, tuple, np.ndarray)):
            if len(value) != self.num_envs:
                raise ValueError(f"reset options: {name} needs {self.num_envs} values, got {len(value)}")
            return list(value)
        return [value] * self.num_envs

    def starts(self, scenario, noise_seed):
        """(scenario positions, noise seeds), one each, from one value or a list of n of each (scenarios
        as positions or ids)."""
        scenarios = [self.bank.index(x) if isinstance(x, str) else x for x in self.per_env(scenario, "scenario")]
        for x in scenarios:
            if not is_integer(x) or not 0 <= x < len(self.bank):
                raise IndexError(f"reset options: scenario {x!r} is not a position of the bank (0..{len(self.bank) - 1})")
        noise = [whole_number(x, "reset options: noise_seed") for x in self.per_env(noise_seed, "noise_seed")]
        return [int(x) for x in scenarios], noise

    def reset(self, seeds, starts=None):
        """(observations, info): every environment drawn from the streams of `seeds` (n ints or Nones, a
        None fresh entropy), or starting `starts` with later automatic starts drawn from those streams."""
        fresh = int(np.random.SeedSequence().entropy) % 2**64
        seeds = [fresh + i if s is None else whole_number(s, "seed") for i, s in enumerate(seeds)]
        if starts is None:
            obs, info = self.native.reset(seeds)
        else:
            self.native.seed(seeds)
            obs, info = self.native.start(*starts)
        self.scenario_index = np.array(info["scenario_index"])
        return obs.astype(self.dtype, copy=False), info

    def step(self, actions):
        if self.continuous is not None:
            actions = self.continuous.native(actions, (self.num_envs,))
        obs, rewards, terminated, truncated, info = self.native.step(np.asarray(actions))
        self.scenario_index = np.array(info["scenario_index"])
        return obs.astype(self.dtype, copy=False), rewards, terminated, truncated, info

    def get_attr(self, owner, name, shared, indices):
        """Each sub-environment's value (for `indices`): one of `shared`, read from `owner`, or
        "scenario" and "scenario_index" of the current episodes."""
        if name in shared:
            return [getattr(owner, name)] * len(indices)
        if name == "scenario_index":
            return [int(self.scenario_index[i]) for i in indices]
        if name == "scenario":
            return [self.bank[int(self.scenario_index[i])] for i in indices]
        raise AttributeError(f"get_attr: the sub-environments have no attribute {name!r} (valid: "
                             f"{', '.join(tuple(shared) + ('scenario', 'scenario_index'))})")

    def observations(self, indices):
        return [self.native.observation(i) for i in indices]


class VectorEnv(_VectorEnvBase):
    """n CamEnvs stepped together on `threads` C++ threads, with batched arrays.

    Gymnasium's next-step autoreset: a sub-environment that ends at step t (terminated[i]) is reset at
    step t + 1, where its action is ignored and it returns its first observation with reward 0
    (info["reset"][i] is True). Its episode's outcome is in info["outcome_*"] at step t, masked by
    info["_outcome_*"]. Scenarios and noise are drawn from per-environment streams of reset's seed, so
    the arrays do not depend on the thread count. With gymnasium importable it is a
    gymnasium.vector.VectorEnv, so that Gymnasium's vector wrappers take it.
    """

    metadata = {"autoreset_mode": "next_step", "render_modes": []}
    spec = None
    render_mode = None
    # The attributes the sub-environments share, for get_attr (they are C++ environments: there is no
    # Python object per sub-environment to ask).
    _SHARED = ("bank", "preset", "options", "metadata", "spec", "render_mode")

    def __init__(self, n, bank, preset="paper", env=None, actions="discrete", threads=1, dtype=np.float64,
                 max_dv_mps=0.1):
        self._batch = _NativeBatch(n, bank, preset, env, actions, threads, dtype, max_dv_mps, same_step=False)
        self.bank, self.preset, self.options = self._batch.bank, preset, self._batch.options
        self.num_envs, self.threads = self._batch.num_envs, self._batch.threads
        self.single_observation_space = self._batch.observation_space()
        self.observation_space = self._batch.observation_space((self.num_envs,))
        self.single_action_space = self._batch.single_action_space
        if self._batch.continuous is None:
            self.action_space = MultiDiscrete(np.full(self.num_envs, 625))
        else:
            self.action_space = self._batch.continuous.space((self.num_envs,))
        self.closed = False
        self._np_random = None
        self._np_random_seed = None

    def reset(self, *, seed=None, options=None):
        """(observations (n, features), infos).

        seed: an int (environment i's stream is derived from it and i), a list of n ints or Nones (one
        per environment; reset(seed=s) is reset(seed=[s] * n)), or None for fresh entropy; it also
        seeds np_random. options: {"scenario": ..., "noise_seed": ...}, each one value for all or a list
        of n (scenarios as positions or ids), to start chosen episodes; later autoresets then draw from
        the streams of the last seed given."""
        self._check_open()
        if seed is None or is_integer(seed):
            seeds = [seed] * self.num_envs
        elif isinstance(seed, (list, tuple)) and len(seed) == self.num_envs:
            seeds = list(seed)
        else:
            raise ValueError(f"seed must be None, an int or a list of {self.num_envs} ints or Nones, got {seed!r}")
        if seed is not None:
            first = seeds[0] if is_integer(seeds[0]) else None
            self._np_random, self._np_random_seed = _np_random(first)
        starts = None
        if options:
            if set(options) != {"scenario", "noise_seed"}:
                raise ValueError("reset options: give both 'scenario' and 'noise_seed' (each one value or a list of "
                                 f"{self.num_envs}); got {sorted(options)}")
            starts = self._batch.starts(options["scenario"], options["noise_seed"])
        return self._batch.reset(seeds, starts)

    @property
    def np_random(self):
        if self._np_random is None:
            self._np_random, self._np_random_seed = _np_random(None)
        return self._np_random

    @np_random.setter
    def np_random(self, value):
        self._np_random = value
        self._np_random_seed = -1

    @property
    def np_random_seed(self):
        return self._np_random_seed

    @property
    def unwrapped(self):
        return self

    def get_attr(self, name):
        """A tuple of each sub-environment's value: shared ones ("bank", "preset", "options", "metadata",
        "spec", "render_mode"), or "scenario" and "scenario_index" of the current episodes."""
        return tuple(self._batch.get_attr(self, name, self._SHARED, range(self.num_envs)))

    def call(self, name, *args, **kwargs):
        """A tuple of each sub-environment's result: "observation" (its full cambench.Observation), or
        get_attr's values (for a non-callable attribute, as Gymnasium does)."""
        if name == "observation":
            if args or kwargs:
                raise TypeError("call('observation') takes no arguments")
            return tuple(self._batch.observations(range(self.num_envs)))
        return self.get_attr(name)

    def set_attr(self, name, values):
        """The sub-environments are C++ environments made from the constructor's arguments: none of their
        attributes can be set; make a new VectorEnv instead."""
        raise AttributeError(f"set_attr: the sub-environments' attributes are fixed at construction ({name!r})")

    def step(self, actions):
        """(observations, rewards, terminated, truncated, infos), each over the n environments."""
        self._check_open()
        return self._batch.step(actions)

    def close(self, **kwargs):
        self.closed = True

    def _check_open(self):
        if self.closed:
            raise ValueError("the environment is closed")

    def __len__(self):
        return self.num_envs

    def __repr__(self):
        return f"<cambench.VectorEnv {self.num_envs} x {self.bank.name} on {self.threads} thread(s)>"

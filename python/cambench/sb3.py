"""Stable-Baselines3's VecEnv stepped on the C++ threads (docs/python.md). Importing this module
needs stable_baselines3; the rest of cambench does not.

    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecMonitor
    import cambench, cambench.sb3
    bank = cambench.generate(50, seed=1, randomised=1)
    vec = VecMonitor(cambench.sb3.VecEnv(8, bank, actions="continuous", threads=2))
    PPO("MlpPolicy", vec).learn(10_000)
"""

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv as _SB3VecEnv

from . import _native
from .envs import _ContinuousActions, _action_mode, _dtype_of, _observation_space, as_bank, is_integer, whole_number
from .spaces import Discrete


class VecEnv(_SB3VecEnv):
    """n CAM environments on `threads` C++ threads with SB3's conventions: an environment whose episode
    ends is reset within the same step (the observation returned is the new episode's first, the last
    one is info["terminal_observation"]), dones are terminated or truncated, and every info has
    "TimeLimit.truncated" (always False: the window's end terminates). Actions and observations are
    CamEnv's (actions="discrete" or the normalised "continuous"; `dtype` float64 or float32). The
    episodes depend on seed() and the actions only, never on `threads`."""

    def __init__(self, n, bank, preset="paper", env=None, actions="discrete", threads=1, dtype=np.float64,
                 max_dv_mps=0.1):
        if not is_integer(n):
            raise TypeError("n: an int is expected")
        self.bank = as_bank(bank)
        if len(self.bank) == 0:
            raise ValueError(f"{self.bank.name}: the bank holds no scenario")
        self.preset = preset
        self.options = dict(_native.environment_options(preset, dict(env or {})))
        self.render_mode = None
        self._index_actions = _action_mode(actions)
        self._dtype = _dtype_of(dtype)
        self._vec = _native._VectorEnv(self.bank, preset, dict(env or {}), int(n), int(threads), self._index_actions,
                                       True)
        self.threads = int(threads)
        if self._index_actions:
            self._continuous = None
            action_space = Discrete(625)
        else:
            self._continuous = _ContinuousActions(self.bank, self.options, max_dv_mps)
            action_space = self._continuous.space()
        super().__init__(int(n), _observation_space(self._vec.feature_bounds, self._dtype), action_space)
        self._actions = None
        self._scenario_index = np.zeros(self.num_envs, dtype=np.int64)

    # SB3's interface.

    def reset(self):
        seeds = [int(np.random.SeedSequence().entropy) % 2**64 + i if s is None else whole_number(s, "seed")
                 for i, s in enumerate(self._seeds)]
        options = [o for o in self._options if o]
        if options:
            if len(options) != self.num_envs or any(set(o) != {"scenario", "noise_seed"} for o in self._options):
                raise ValueError("set_options: every environment needs {'scenario': ..., 'noise_seed': ...}")
            scenarios = [self.bank.index(o["scenario"]) if isinstance(o["scenario"], str) else o["scenario"]
                         for o in self._options]
            self._vec.reset(seeds)
            obs, info = self._vec.start([int(x) for x in scenarios],
                                        [whole_number(o["noise_seed"], "noise_seed") for o in self._options])
        else:
            obs, info = self._vec.reset(seeds)
        self._reset_seeds()
        self._reset_options()
        self.reset_infos = self._infos(info, np.zeros(self.num_envs, dtype=bool))
        self._scenario_index = np.array(info["scenario_index"])
        return obs.astype(self._dtype, copy=False)

    def step_async(self, actions):
        self._actions = actions

    def step_wait(self):
        if self._actions is None:
            raise ValueError("step_wait() without step_async()")
        actions = np.asarray(self._actions)
        self._actions = None
        if self._continuous is not None:
            actions = self._continuous.native(actions, (self.num_envs,))
        elif actions.ndim == 2 and actions.shape[1] == 1:  # (n, 1), as some callers give discrete actions
            actions = actions[:, 0]
        obs, rewards, terminated, truncated, info = self._vec.step(actions)
        dones = np.logical_or(terminated, truncated)
        infos = self._infos(info, dones)
        for k in np.flatnonzero(dones):
            infos[k]["terminal_observation"] = info["terminal_observation"][k].astype(self._dtype)
            infos[k]["TimeLimit.truncated"] = bool(truncated[k] and not terminated[k])
        self._scenario_index = np.array(info["scenario_index"])
        return obs.astype(self._dtype, copy=False), rewards.astype(np.float32), dones, infos

    def close(self):
        self.closed = True

    def get_attr(self, attr_name, indices=None):
        shared = ("bank", "preset", "options", "render_mode", "observation_space", "action_space")
        idx = list(self._get_indices(indices))
        if attr_name in shared:
            return [getattr(self, attr_name)] * len(idx)
        if attr_name == "scenario_index":
            return [int(self._scenario_index[i]) for i in idx]
        if attr_name == "scenario":
            return [self.bank[int(self._scenario_index[i])] for i in idx]
        raise AttributeError(f"get_attr: the sub-environments have no attribute {attr_name!r} (valid: "
                             f"{', '.join(shared + ('scenario', 'scenario_index'))})")

    def set_attr(self, attr_name, value, indices=None):
        raise AttributeError(f"set_attr: the sub-environments' attributes are fixed at construction ({attr_name!r})")

    def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
        if method_name != "observation" or method_args or method_kwargs:
            raise AttributeError(f"env_method: only 'observation' (no arguments) is available, got {method_name!r}")
        return [self._vec.observation(i) for i in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False for _ in self._get_indices(indices)]

    def _infos(self, info, dones):
        """SB3's list of per-environment dicts from the batch's arrays; an ended episode's outcome under
        "outcome"."""
        out = []
        for k in range(self.num_envs):
            d = {"time_s": float(info["time_s"][k]), "fuel_left_mps": float(info["fuel_left_mps"][k]),
                 "predicted_pc_max": float(info["predicted_pc_max"][k]), "burned": bool(info["burned"][k]),
                 "scenario_index": int(info["scenario_index"][k]), "TimeLimit.truncated": False}
            if dones[k]:
                d["outcome"] = {"return": float(info["outcome_return"][k]), "pc_total": float(info["outcome_pc_total"][k]),
                                "dv_mps": float(info["outcome_dv_mps"][k]),
                                "collision": bool(info["outcome_collision"][k]),
                                "thresholds_met": bool(info["outcome_thresholds_met"][k])}
            out.append(d)
        return out

    def __repr__(self):
        return f"<cambench.sb3.VecEnv {self.num_envs} x {self.bank.name} on {self.threads} thread(s)>"

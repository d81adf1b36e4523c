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

from .envs import _NativeBatch


class VecEnv(_SB3VecEnv):
    """n CAM environments on `threads` C++ threads with SB3's conventions: an environment whose episode
    ends is reset within the same step (the observation returned is the new episode's first, the last
    one is info["terminal_observation"]), dones are terminated or truncated, and every info has
    "TimeLimit.truncated" (always False: the window's end terminates). Actions and observations are
    CamEnv's (actions="discrete" or the normalised "continuous"; `dtype` float64 or float32). The
    episodes depend on seed() and the actions only, never on `threads`."""

    def __init__(self, n, bank, preset="paper", env=None, actions="discrete", threads=1, dtype=np.float64,
                 max_dv_mps=0.1):
        self._batch = _NativeBatch(n, bank, preset, env, actions, threads, dtype, max_dv_mps, same_step=True)
        self.bank, self.preset, self.options = self._batch.bank, preset, self._batch.options
        self.threads = self._batch.threads
        self.render_mode = None
        super().__init__(self._batch.num_envs, self._batch.observation_space(), self._batch.single_action_space)
        self._actions = None

    # SB3's interface.

    def reset(self):
        starts = None
        if any(self._options):
            if any(set(o) != {"scenario", "noise_seed"} for o in self._options):
                raise ValueError("set_options: every environment needs {'scenario': ..., 'noise_seed': ...}")
            starts = self._batch.starts([o["scenario"] for o in self._options], [o["noise_seed"] for o in self._options])
        obs, info = self._batch.reset(self._seeds, starts)
        self._reset_seeds()
        self._reset_options()
        self.reset_infos = self._infos(info, np.zeros(self.num_envs, dtype=bool))
        return obs

    def step_async(self, actions):
        self._actions = actions

    def step_wait(self):
        if self._actions is None:
            raise ValueError("step_wait() without step_async()")
        actions = np.asarray(self._actions)
        self._actions = None
        if self._batch.continuous is None and actions.ndim == 2 and actions.shape[1] == 1:
            actions = actions[:, 0]  # (n, 1), as some callers give discrete actions
        obs, rewards, terminated, truncated, info = self._batch.step(actions)
        dones = np.logical_or(terminated, truncated)
        infos = self._infos(info, dones)
        for k in np.flatnonzero(dones):
            infos[k]["terminal_observation"] = info["terminal_observation"][k].astype(self._batch.dtype)
            infos[k]["TimeLimit.truncated"] = bool(truncated[k] and not terminated[k])
        return obs, rewards.astype(np.float32), dones, infos

    def close(self):
        self.closed = True

    def get_attr(self, attr_name, indices=None):
        shared = ("bank", "preset", "options", "render_mode", "observation_space", "action_space")
        return self._batch.get_attr(self, attr_name, shared, list(self._get_indices(indices)))

    def set_attr(self, attr_name, value, indices=None):
        raise AttributeError(f"set_attr: the sub-environments' attributes are fixed at construction ({attr_name!r})")

    def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
        if method_name != "observation" or method_args or method_kwargs:
            raise AttributeError(f"env_method: only 'observation' (no arguments) is available, got {method_name!r}")
        return self._batch.observations(self._get_indices(indices))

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

"""cambench for Python: the CAM benchmark's environment, banks, policies and runner (docs/python.md).

    import cambench
    bank = cambench.generate(20, seed=1, randomised=1)
    env = cambench.CamEnv(bank)
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    cambench.run(bank, ["noop", cambench.policies.Threshold], out="results", seeds=(0, 1))
"""

from . import policies, render
from ._native import (
    Bank,
    BankError,
    CdmError,
    EpisodeInfo,
    Observation,
    PluginError,
    PredictedConjunction,
    PropagationError,
    Registry,
    Scenario,
    ScenarioError,
    Sgp4Error,
    SpaceNavigatorError,
    TleError,
    UsageError,
    build_info,
    environment_keys,
    environment_options,
    episode_seeds,
    generate,
    import_cdm,
    import_space_navigator,
    load_bank,
    parse_bank,
    presets,
)
from .envs import CamEnv, VectorEnv
from .policies import check_policy
from .run import run

__version__ = build_info()["version"]

# With gymnasium importable, `gymnasium.make("cambench/CamEnv-v0", bank=..., preset=..., actions=...)`.
try:
    import gymnasium as _gymnasium
except ImportError:  # pragma: no cover - depends on the machine
    _gymnasium = None
if _gymnasium is not None and "cambench/CamEnv-v0" not in _gymnasium.registry:
    _gymnasium.register(id="cambench/CamEnv-v0", entry_point="cambench.envs:CamEnv")

__all__ = [
    "Bank", "BankError", "CamEnv", "CdmError", "EpisodeInfo", "Observation", "PluginError",
    "PredictedConjunction", "PropagationError", "Registry", "Scenario", "ScenarioError", "Sgp4Error",
    "SpaceNavigatorError", "TleError", "UsageError", "VectorEnv",
    "build_info", "check_policy", "environment_keys", "environment_options", "episode_seeds", "generate",
    "import_cdm", "import_space_navigator", "load_bank", "parse_bank", "policies", "presets", "render", "run",
]

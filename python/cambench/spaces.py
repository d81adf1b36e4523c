"""Action and observation spaces: gymnasium.spaces when gymnasium can be imported, otherwise two small
classes with the same attributes (shape, dtype, n, low, high, sample(), contains(), seed())."""

import numpy as np

try:  # gymnasium is optional: used when present so that its wrappers and checkers accept the spaces
    from gymnasium.spaces import Box, Discrete, MultiDiscrete  # noqa: F401

    GYMNASIUM = True
except ImportError:  # pragma: no cover - depends on the machine
    GYMNASIUM = False

    class _Space:
        def __init__(self, shape, dtype, seed=None):
            self.shape = tuple(shape)
            self.dtype = np.dtype(dtype)
            self._np_random = None
            if seed is not None:
                self.seed(seed)

        @property
        def np_random(self):
            if self._np_random is None:
                self.seed()
            return self._np_random

        def seed(self, seed=None):
            self._np_random = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))
            return [seed]

    class Discrete(_Space):
        """{start, ..., start + n - 1}."""

        def __init__(self, n, seed=None, start=0):
            super().__init__((), np.int64, seed)
            self.n = int(n)
            self.start = int(start)

        def sample(self, mask=None):
            return np.int64(self.start + self.np_random.integers(self.n))

        def contains(self, x):
            if isinstance(x, (bool, np.bool_)):
                return False
            if isinstance(x, (int, np.integer)) or (isinstance(x, np.ndarray) and x.shape == () and x.dtype.kind in "iu"):
                return self.start <= int(x) < self.start + self.n
            return False

        __contains__ = contains

        def __eq__(self, other):
            return isinstance(other, Discrete) and self.n == other.n and self.start == other.start

        def __repr__(self):
            return f"Discrete({self.n})"

    class Box(_Space):
        """The box low <= x <= high, elementwise."""

        def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
            shape = tuple(shape) if shape is not None else np.shape(low)
            super().__init__(shape, dtype, seed)
            self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), shape).copy()
            self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), shape).copy()

        def sample(self, mask=None):
            # Unbounded sides as gymnasium samples them: normal or shifted exponential draws.
            low, high = self.low, self.high
            out = np.empty(self.shape, dtype=self.dtype)
            lo_ok, hi_ok = np.isfinite(low), np.isfinite(high)
            both, none = lo_ok & hi_ok, ~lo_ok & ~hi_ok
            out[both] = self.np_random.uniform(low[both], high[both])
            out[none] = self.np_random.normal(size=none.sum())
            only_lo, only_hi = lo_ok & ~hi_ok, ~lo_ok & hi_ok
            out[only_lo] = low[only_lo] + self.np_random.exponential(size=only_lo.sum())
            out[only_hi] = high[only_hi] - self.np_random.exponential(size=only_hi.sum())
            return out

        def contains(self, x):
            x = np.asarray(x)
            return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

        __contains__ = contains

        def __eq__(self, other):
            return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                    and np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))

        def __repr__(self):
            return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    class MultiDiscrete(_Space):
        """One Discrete(n) per element of nvec."""

        def __init__(self, nvec, dtype=np.int64, seed=None):
            self.nvec = np.asarray(nvec, dtype=dtype)
            super().__init__(self.nvec.shape, dtype, seed)

        def sample(self, mask=None):
            return (self.np_random.random(self.nvec.shape) * self.nvec).astype(self.dtype)

        def contains(self, x):
            x = np.asarray(x)
            return x.shape == self.shape and x.dtype.kind in "iu" and bool(np.all((x >= 0) & (x < self.nvec)))

        __contains__ = contains

        def __eq__(self, other):
            return isinstance(other, MultiDiscrete) and np.array_equal(self.nvec, other.nvec)

        def __repr__(self):
            return f"MultiDiscrete({self.nvec})"


__all__ = ["Box", "Discrete", "MultiDiscrete", "GYMNASIUM"]

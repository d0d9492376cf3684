"""A minimal Box space with Gymnasium's interface, used when gymnasium is not installed."""
import numpy as np


class Box:
    """A box in R^n: shape, dtype, low, high; sample(), contains(), seed() as gymnasium.spaces.Box."""

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        self.dtype = np.dtype(dtype)
        if shape is None:
            shape = np.shape(low) if np.ndim(low) else np.shape(high)
        self.shape = tuple(int(s) for s in shape)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        self.np_random = np.random.default_rng(seed)

    def seed(self, seed=None):
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        """Uniform where bounded, normal where unbounded (as Gymnasium)."""
        low = np.where(np.isfinite(self.low), self.low, -1.0).astype(np.float64)
        high = np.where(np.isfinite(self.high), self.high, 1.0).astype(np.float64)
        draw = self.np_random.uniform(low, high)
        unbounded = ~(np.isfinite(self.low) & np.isfinite(self.high))
        draw[unbounded] = self.np_random.normal(size=int(unbounded.sum()))
        return draw.astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __contains__(self, x):
        return self.contains(x)

    def __repr__(self):
        return "Box(%s, %s)" % (self.shape, self.dtype)

"""The PPO pieces the examples share (ppo_walk.py, train_push_residual.py): observation
normalisation, the actor-critic network and the clipped-surrogate update."""
import numpy as np
import torch
from torch import nn


class RunningNorm:
    """Observation normalisation by running mean and variance (Welford, batched), clipped."""

    def __init__(self, size, clip=10.0):
        self.mean, self.var, self.count, self.clip = np.zeros(size), np.ones(size), 1e-4, clip

    def update(self, batch):
        mean, var, count = batch.mean(0), batch.var(0), batch.shape[0]
        delta, total = mean - self.mean, self.count + count
        self.mean = self.mean + delta * count / total
        self.var = (self.var * self.count + var * count + delta ** 2 * self.count * count / total) / total
        self.count = total

    def std(self):
        return np.sqrt(self.var + 1e-8)

    def __call__(self, obs):
        return np.clip((obs - self.mean) / self.std(), -self.clip, self.clip).astype(np.float32)


class ActorCritic(nn.Module):
    """Two tanh MLPs; the actor starts as a zero residual (the engine alone) with small exploration."""

    def __init__(self, obs_size, action_size, hidden=64, log_std=-1.0):
        super().__init__()
        self.actor = nn.Sequential(nn.Linear(obs_size, hidden), nn.Tanh(), nn.Linear(hidden, hidden), nn.Tanh(),
                                   nn.Linear(hidden, action_size))
        self.critic = nn.Sequential(nn.Linear(obs_size, hidden), nn.Tanh(), nn.Linear(hidden, hidden), nn.Tanh(),
                                    nn.Linear(hidden, 1))
        nn.init.zeros_(self.actor[-1].bias)
        self.actor[-1].weight.data.mul_(0.01)
        self.log_std = nn.Parameter(torch.full((action_size,), float(log_std)))

    def distribution(self, obs):
        return torch.distributions.Normal(self.actor(obs), self.log_std.exp())

    def value(self, obs):
        return self.critic(obs).squeeze(-1)


def ppo_update(model, optimizer, obs, act, logp, adv, ret, epochs, minibatch, clip=0.2):
    """Epochs of minibatch steps on the clipped surrogate plus half the value loss."""
    for _ in range(epochs):
        for idx in torch.randperm(len(obs)).split(minibatch):
            dist = model.distribution(obs[idx])
            ratio = (dist.log_prob(act[idx]).sum(-1) - logp[idx]).exp()
            a = (adv[idx] - adv[idx].mean()) / (adv[idx].std() + 1e-8)
            policy_loss = -torch.min(ratio * a, ratio.clamp(1 - clip, 1 + clip) * a).mean()
            value_loss = ((model.value(obs[idx]) - ret[idx]) ** 2).mean()
            optimizer.zero_grad()
            (policy_loss + 0.5 * value_loss).backward()
            nn.utils.clip_grad_norm_(model.parameters(), 0.5)
            optimizer.step()

"""DDPG actor and critic with hand-written backpropagation on flat parameter buffers.

Why not autograd: a baselines update (batch 256, 3 x 256 hidden) is about twenty small matrix
products, and on one CPU core autograd's bookkeeping costs as much as the products themselves.
Keeping each network's weights in one flat tensor makes Adam, the polyak update and the bf16
weight cast one operation per network. tests/test_ddpg.py checks every gradient against autograd.

The losses are baselines HER's (Plappert et al. 2018):
  y        = clip(r + gamma * Q'(o2, g, pi'(o2, g)), -1/(1-gamma), 0)
  L_critic = mean((y - Q(o, g, u))^2)
  L_actor  = -mean(Q(o, g, pi(o, g))) + action_l2 * mean((pi / max_u)^2)
Both gradients come from the same main parameters before either Adam step. With W workers,
baselines' MpiAdam (``scale_grad_by_procs=False``) steps on the sum of the W workers' gradients of
their own batch means, which is W times the gradient of the mean over the union of their batches:
``workers`` is that W.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import torch

PRECISIONS = ("fp32", "bf16")
_BF16_MIN_WIDTH = 64


class FlatMLP:
    """ReLU MLP whose layers are views into one flat parameter tensor; weights stored (in, out)."""

    def __init__(self, sizes: list[int], generator: torch.Generator) -> None:
        self.sizes = sizes
        shapes = [(sizes[i], sizes[i + 1]) for i in range(len(sizes) - 1)]
        n_params = sum(i * o + o for i, o in shapes)
        self.flat = torch.zeros(n_params, dtype=torch.float32)
        self.grad = torch.zeros(n_params, dtype=torch.float32)
        self.weights, self.biases = self._views(self.flat, shapes)
        self.grad_weights, self.grad_biases = self._views(self.grad, shapes)
        for w in self.weights:
            # Glorot uniform with zero bias: TensorFlow's dense-layer default that baselines uses.
            bound = math.sqrt(6.0 / (w.shape[0] + w.shape[1]))
            w.copy_(torch.rand(w.shape, generator=generator) * (2 * bound) - bound)
        self.compute_weights, self.compute_biases = self.weights, self.biases

    @staticmethod
    def _views(flat: torch.Tensor, shapes: list[tuple[int, int]]) -> tuple[list[torch.Tensor], list[torch.Tensor]]:
        weights, biases, offset = [], [], 0
        for n_in, n_out in shapes:
            weights.append(flat[offset : offset + n_in * n_out].view(n_in, n_out))
            offset += n_in * n_out
            biases.append(flat[offset : offset + n_out])
            offset += n_out
        return weights, biases

    def prepare(self, precision: str) -> None:
        """Cast the parameters once for all products of one update (a no-op in fp32).

        In bf16 only the wide hidden-to-hidden layers are cast: their products run on the AMX/AVX512
        bf16 units about five times faster, while a product with a thin side (the input layer, the
        output layer) is faster in fp32 on one core.
        """
        self.compute_weights, self.compute_biases = list(self.weights), list(self.biases)
        if precision == "bf16":
            for i, w in enumerate(self.weights):
                if min(w.shape) >= _BF16_MIN_WIDTH:
                    self.compute_weights[i] = w.to(torch.bfloat16)
                    self.compute_biases[i] = self.biases[i].to(torch.bfloat16)

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, list[torch.Tensor]]:
        """Output (fp32, no final activation) and each layer's input, kept for backward."""
        inputs = []
        last = len(self.weights) - 1
        for i, (w, b) in enumerate(zip(self.compute_weights, self.compute_biases, strict=True)):
            x = x.to(w.dtype)
            inputs.append(x)
            x = torch.addmm(b, x, w)
            if i < last:
                x = torch.relu_(x)
        return x.float(), inputs

    def backward(
        self, d_out: torch.Tensor, inputs: list[torch.Tensor], weight_grads: bool, input_cols: slice | None
    ) -> torch.Tensor | None:
        """Backpropagate d_out; write weight gradients into ``grad`` when asked.

        Returns the gradient with respect to the input columns ``input_cols`` (None: not needed).
        """
        d = d_out
        for i in range(len(self.weights) - 1, -1, -1):
            w = self.compute_weights[i]
            d = d.to(w.dtype)
            if weight_grads:
                if w.dtype == torch.float32:
                    torch.mm(inputs[i].t(), d, out=self.grad_weights[i])
                    torch.sum(d, dim=0, out=self.grad_biases[i])
                else:
                    self.grad_weights[i].copy_(torch.mm(inputs[i].t(), d))
                    self.grad_biases[i].copy_(d.sum(dim=0, dtype=torch.float32))
            if i == 0:
                return None if input_cols is None else torch.mm(d, w[input_cols].t()).float()
            # inputs[i] is the ReLU output of layer i-1: the gradient passes where it is positive.
            d = torch.ops.aten.threshold_backward(torch.mm(d, w.t()), inputs[i], 0.0)
        return None


class Adam:
    """Adam exactly as baselines' MpiAdam: step = lr * sqrt(1 - b2^t) / (1 - b1^t) * m / (sqrt(v) + eps)."""

    def __init__(self, net: FlatMLP, lr: float, beta1: float = 0.9, beta2: float = 0.999, eps: float = 1e-8):
        self.net, self.lr, self.beta1, self.beta2, self.eps = net, lr, beta1, beta2, eps
        self.m = torch.zeros_like(net.flat)
        self.v = torch.zeros_like(net.flat)
        self.t = 0

    def step(self) -> None:
        self.t += 1
        g = self.net.grad
        self.m.mul_(self.beta1).add_(g, alpha=1 - self.beta1)
        self.v.mul_(self.beta2).addcmul_(g, g, value=1 - self.beta2)
        step = self.lr * math.sqrt(1 - self.beta2**self.t) / (1 - self.beta1**self.t)
        self.net.flat.addcdiv_(self.m, self.v.sqrt().add_(self.eps), value=-step)


@dataclass
class UpdateStats:
    critic_loss: torch.Tensor
    actor_loss: torch.Tensor


class DDPG:
    """Actor pi(o_n, g_n) = max_u * tanh(MLP) and critic Q(o_n, g_n, u / max_u), with targets."""

    def __init__(
        self,
        *,
        input_dim: int,
        action_dim: int,
        max_u: float,
        hidden: tuple[int, ...],
        gamma: float,
        polyak: float,
        q_lr: float,
        pi_lr: float,
        action_l2: float,
        generator: torch.Generator,
        precision: str = "fp32",
        workers: int = 1,
    ) -> None:
        if precision not in PRECISIONS:
            raise ValueError(f"precision {precision!r} is not one of {PRECISIONS}")
        if workers < 1:
            raise ValueError(f"workers = {workers!r} must be >= 1")
        self.action_dim, self.max_u, self.workers = action_dim, max_u, workers
        self.gamma, self.polyak, self.action_l2, self.precision = gamma, polyak, action_l2, precision
        # gamma = 1 makes baselines' clip 1/(1-gamma) a division by zero: the lower clip vanishes.
        self.clip_return = math.inf if gamma >= 1.0 else 1.0 / (1.0 - gamma)
        self.actor = FlatMLP([input_dim, *hidden, action_dim], generator)
        self.critic = FlatMLP([input_dim + action_dim, *hidden, 1], generator)
        self.actor_target = FlatMLP([input_dim, *hidden, action_dim], generator)
        self.critic_target = FlatMLP([input_dim + action_dim, *hidden, 1], generator)
        self.actor_target.flat.copy_(self.actor.flat)
        self.critic_target.flat.copy_(self.critic.flat)
        self.actor_opt = Adam(self.actor, pi_lr)
        self.critic_opt = Adam(self.critic, q_lr)
        self._prepare(self.actor_target, self.critic_target)

    def _prepare(self, *nets: FlatMLP) -> None:
        for net in nets:
            net.prepare(self.precision)

    def act(self, inputs: torch.Tensor) -> torch.Tensor:
        """Deterministic actions for normalised inputs [o_n, g_n].

        Acting is always fp32: a handful of rows per step, where a bf16 cast of the weights
        would cost more than it saves.
        """
        self.actor.prepare("fp32")
        out, _ = self.actor.forward(inputs)
        return torch.tanh(out) * self.max_u

    def q_value(self, inputs: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        self.critic.prepare("fp32")
        q, _ = self.critic.forward(torch.cat([inputs, actions / self.max_u], dim=1))
        return q

    def td_targets(self, inputs2: torch.Tensor, rewards: torch.Tensor) -> torch.Tensor:
        """y = clip(r + gamma * Q'(o2, g, pi'(o2, g)), -clip_return, 0), with the prepared targets."""
        a2_pre, _ = self.actor_target.forward(inputs2)
        q2, _ = self.critic_target.forward(torch.cat([inputs2, torch.tanh(a2_pre)], dim=1))
        return torch.clamp(rewards.view(-1, 1) + self.gamma * q2, -self.clip_return, 0.0)

    def update(self, inputs: torch.Tensor, inputs2: torch.Tensor, actions: torch.Tensor, rewards: torch.Tensor
               ) -> UpdateStats:
        """One gradient step of critic and actor on a batch; inputs are normalised [o, g].

        The batch is the union of the W workers' batches, in equal parts; the losses returned are
        its means, the gradients stepped on are the sum of the per-worker means' gradients.
        """
        # The targets change once per cycle and are prepared then (update_targets).
        self._prepare(self.actor, self.critic)
        batch = inputs.shape[0]
        target = self.td_targets(inputs2, rewards)

        q, critic_inputs = self.critic.forward(torch.cat([inputs, actions / self.max_u], dim=1))
        td = q - target
        critic_loss = td.square().mean()
        # The sum over W workers of their batch means weighs each sample W / batch.
        self.critic.backward(td * (2.0 * self.workers / batch), critic_inputs, weight_grads=True, input_cols=None)

        a_pre, actor_inputs = self.actor.forward(inputs)
        p = torch.tanh(a_pre)  # pi / max_u
        q_pi, q_pi_inputs = self.critic.forward(torch.cat([inputs, p], dim=1))
        actor_loss = -q_pi.mean() + self.action_l2 * p.square().mean()
        action_cols = slice(inputs.shape[1], inputs.shape[1] + self.action_dim)
        d_q = torch.full_like(q_pi, -self.workers / batch)
        d_p = self.critic.backward(d_q, q_pi_inputs, weight_grads=False, input_cols=action_cols)
        d_p = d_p + p * (2.0 * self.action_l2 * self.workers / p.numel())
        self.actor.backward(d_p * (1.0 - p.square()), actor_inputs, weight_grads=True, input_cols=None)

        self.critic_opt.step()
        self.actor_opt.step()
        return UpdateStats(critic_loss=critic_loss, actor_loss=actor_loss)

    _NETS = ("actor", "critic", "actor_target", "critic_target")

    def state(self) -> tuple[dict[str, int], dict[str, np.ndarray]]:
        """(Adam step counts, arrays: the four networks' flat parameters and both Adams' moments)."""
        arrays = {f"{name}.flat": getattr(self, name).flat.numpy().copy() for name in self._NETS}
        for name in ("actor", "critic"):
            opt = getattr(self, f"{name}_opt")
            arrays[f"{name}_opt.m"], arrays[f"{name}_opt.v"] = opt.m.numpy().copy(), opt.v.numpy().copy()
        return {"actor_opt.t": self.actor_opt.t, "critic_opt.t": self.critic_opt.t}, arrays

    def load_state(self, counts: dict[str, int], arrays: dict[str, np.ndarray]) -> None:
        """Restore what :meth:`state` returned, in place (the layer views stay valid)."""
        for name in self._NETS:
            getattr(self, name).flat.copy_(torch.from_numpy(arrays[f"{name}.flat"]))
        for name in ("actor", "critic"):
            opt = getattr(self, f"{name}_opt")
            opt.m.copy_(torch.from_numpy(arrays[f"{name}_opt.m"]))
            opt.v.copy_(torch.from_numpy(arrays[f"{name}_opt.v"]))
            opt.t = int(counts[f"{name}_opt.t"])
        self._prepare(self.actor_target, self.critic_target)

    def update_targets(self) -> None:
        """target <- polyak * target + (1 - polyak) * main (baselines' semantics, once per cycle)."""
        for main, target in ((self.actor, self.actor_target), (self.critic, self.critic_target)):
            target.flat.mul_(self.polyak).add_(main.flat, alpha=1.0 - self.polyak)
        self._prepare(self.actor_target, self.critic_target)

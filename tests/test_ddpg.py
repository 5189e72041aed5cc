"""The hand-written backpropagation against autograd, and the update rules of baselines."""

import math

import pytest
import torch

from gaher.ddpg import DDPG, Adam, FlatMLP


def _autograd_mlp(net: FlatMLP, x: torch.Tensor) -> tuple[torch.Tensor, list[torch.Tensor]]:
    params = [p.clone().requires_grad_(True) for pair in zip(net.weights, net.biases, strict=True) for p in pair]
    h = x
    for i in range(0, len(params), 2):
        h = h @ params[i] + params[i + 1]
        if i < len(params) - 2:
            h = torch.relu(h)
    return h, params


def _agent(precision: str = "fp32", gamma: float = 0.98, polyak: float = 0.95) -> DDPG:
    return DDPG(6, 2, 1.0, (32, 32), gamma, polyak, 1e-3, 1e-3, 1.0, torch.Generator().manual_seed(0), precision)


def _batch(n: int = 16, seed: int = 1):
    g = torch.Generator().manual_seed(seed)
    return (torch.randn(n, 6, generator=g), torch.randn(n, 6, generator=g),
            torch.rand(n, 2, generator=g) * 2 - 1, -torch.rand(n, generator=g))


def test_mlp_backward_matches_autograd():
    net = FlatMLP([5, 7, 7, 3], torch.Generator().manual_seed(0))
    net.prepare("fp32")
    x = torch.randn(9, 5, generator=torch.Generator().manual_seed(2))
    d_out = torch.randn(9, 3, generator=torch.Generator().manual_seed(3))
    out, inputs = net.forward(x)
    d_x = net.backward(d_out, inputs, weight_grads=True, input_cols=slice(2, 5))
    x_ref = x.clone().requires_grad_(True)
    ref_out, params = _autograd_mlp(net, x_ref)
    (ref_out * d_out).sum().backward()
    torch.testing.assert_close(out, ref_out.detach())
    torch.testing.assert_close(d_x, x_ref.grad[:, 2:5])
    for i, (gw, gb) in enumerate(zip(net.grad_weights, net.grad_biases, strict=True)):
        torch.testing.assert_close(gw, params[2 * i].grad)
        torch.testing.assert_close(gb, params[2 * i + 1].grad)


def test_update_gradients_match_autograd_losses():
    agent = _agent()
    o, o2, u, r = _batch()
    actor = [p.clone().requires_grad_(True) for pair in zip(agent.actor.weights, agent.actor.biases, strict=True)
             for p in pair]
    critic = [p.clone().requires_grad_(True) for pair in zip(agent.critic.weights, agent.critic.biases, strict=True)
              for p in pair]

    def run(params, x):
        for i in range(0, len(params), 2):
            x = x @ params[i] + params[i + 1]
            if i < len(params) - 2:
                x = torch.relu(x)
        return x

    with torch.no_grad():
        agent._prepare(agent.actor_target, agent.critic_target)
        target = agent.critic_target_values(o2, r)
    q = run(critic, torch.cat([o, u], 1))
    critic_loss = ((target - q) ** 2).mean()
    p = torch.tanh(run(actor, o))
    critic_frozen = [c.detach() for c in critic]
    actor_loss = -run(critic_frozen, torch.cat([o, p], 1)).mean() + 1.0 * (p**2).mean()
    critic_grads = torch.autograd.grad(critic_loss, critic)
    actor_grads = torch.autograd.grad(actor_loss, actor)

    stats = agent.update(o, o2, u, r)
    torch.testing.assert_close(stats.critic_loss, critic_loss.detach())
    torch.testing.assert_close(stats.actor_loss, actor_loss.detach())
    flat_critic = torch.cat([g.reshape(-1) for g in critic_grads])
    flat_actor = torch.cat([g.reshape(-1) for g in actor_grads])
    torch.testing.assert_close(agent.critic.grad, flat_critic)
    torch.testing.assert_close(agent.actor.grad, flat_actor)


def test_bf16_update_is_close_to_fp32():
    o, o2, u, r = _batch(64)
    fp32, bf16 = _agent("fp32"), _agent("bf16")
    a, b = fp32.update(o, o2, u, r), bf16.update(o, o2, u, r)
    assert math.isclose(float(a.critic_loss), float(b.critic_loss), rel_tol=0.05)
    cos = torch.nn.functional.cosine_similarity(fp32.critic.grad, bf16.critic.grad, dim=0)
    assert float(cos) > 0.99


def test_adam_step_is_baselines_mpi_adam():
    net = FlatMLP([1, 1], torch.Generator().manual_seed(0))
    start = net.flat.clone()
    net.grad.copy_(torch.tensor([0.5, -2.0]))
    opt = Adam(net, lr=0.1)
    opt.step()
    # t = 1: m = 0.1 g, v = 0.001 g^2, step = lr * sqrt(1 - 0.999) / (1 - 0.9) * m / (sqrt(v) + eps)
    m, v = 0.1 * net.grad, 0.001 * net.grad**2
    expected = start - 0.1 * math.sqrt(0.001) / 0.1 * m / (v.sqrt() + 1e-8)
    torch.testing.assert_close(net.flat, expected)


def test_polyak_moves_target_towards_main_by_one_minus_polyak():
    agent = _agent(polyak=0.9)
    agent.actor.flat.add_(1.0)
    before = agent.actor_target.flat.clone()
    agent.update_targets()
    torch.testing.assert_close(agent.actor_target.flat, 0.9 * before + 0.1 * agent.actor.flat)


def test_polyak_one_freezes_target():
    agent = _agent(polyak=1.0)
    agent.critic.flat.add_(1.0)
    before = agent.critic_target.flat.clone()
    agent.update_targets()
    torch.testing.assert_close(agent.critic_target.flat, before)


@pytest.mark.parametrize("gamma", [0.5, 0.98])
def test_target_is_clipped_to_minus_one_over_one_minus_gamma_and_zero(gamma):
    agent = _agent(gamma=gamma)
    agent.critic_target.biases[-1].fill_(1e6)  # Q' huge positive: y clips to 0
    agent._prepare(agent.actor_target, agent.critic_target)
    o2 = torch.zeros(4, 6)
    assert torch.equal(agent.critic_target_values(o2, torch.zeros(4)), torch.zeros(4, 1))
    agent.critic_target.biases[-1].fill_(-1e6)  # Q' huge negative: y clips to -1/(1-gamma)
    y = agent.critic_target_values(o2, torch.zeros(4))
    torch.testing.assert_close(y, torch.full((4, 1), -1.0 / (1.0 - gamma)))


def test_gamma_one_has_no_lower_clip():
    agent = _agent(gamma=1.0)
    assert agent.clip_return == math.inf
    agent.critic_target.biases[-1].fill_(-1e6)
    agent._prepare(agent.actor_target, agent.critic_target)
    y = agent.critic_target_values(torch.zeros(2, 6), -torch.ones(2))
    assert torch.all(y < -1e5) and torch.all(torch.isfinite(y))

"""The hand-written backpropagation against an independent autograd reference, and baselines' update rules.

The reference below recomputes baselines HER's losses from the agent's parameters with torch autograd,
sharing nothing with gaher.ddpg but the parameter values. max_u, action_l2 and gamma are chosen away from
1 so that a dropped ``/ max_u``, ``action_l2`` or ``gamma`` changes the result.
"""

import math

import pytest
import torch

from gaher.ddpg import DDPG, Adam, FlatMLP

MAX_U, ACTION_L2, GAMMA = 2.0, 0.5, 0.9


def _autograd_mlp(net: FlatMLP, x: torch.Tensor) -> tuple[torch.Tensor, list[torch.Tensor]]:
    params = [p.clone().requires_grad_(True) for pair in zip(net.weights, net.biases, strict=True) for p in pair]
    return _run(params, x), params


def _run(params: list[torch.Tensor], x: torch.Tensor) -> torch.Tensor:
    for i in range(0, len(params), 2):
        x = x @ params[i] + params[i + 1]
        if i < len(params) - 2:
            x = torch.relu(x)
    return x


def _params(net: FlatMLP, grad: bool = False) -> list[torch.Tensor]:
    return [p.clone().requires_grad_(grad) for pair in zip(net.weights, net.biases, strict=True) for p in pair]


def _agent(precision: str = "fp32", gamma: float = GAMMA, polyak: float = 0.95, hidden=(32, 32),
           workers: int = 1) -> DDPG:
    return DDPG(input_dim=6, action_dim=2, max_u=MAX_U, hidden=hidden, gamma=gamma, polyak=polyak, q_lr=1e-3,
                pi_lr=1e-3, action_l2=ACTION_L2, generator=torch.Generator().manual_seed(0), precision=precision,
                workers=workers)


def _batch(n: int = 16, seed: int = 1):
    g = torch.Generator().manual_seed(seed)
    return (torch.randn(n, 6, generator=g), torch.randn(n, 6, generator=g),
            (torch.rand(n, 2, generator=g) * 2 - 1) * MAX_U, -0.5 - torch.rand(n, generator=g))


def _perturb_targets(agent: DDPG) -> None:
    """Targets different from the main networks, with Q' far from 0, so that gamma matters."""
    g = torch.Generator().manual_seed(7)
    for net in (agent.actor_target, agent.critic_target):
        net.flat.add_(0.1 * torch.randn(net.flat.shape, generator=g))
    agent.critic_target.biases[-1].fill_(-3.0)
    agent._prepare(agent.actor_target, agent.critic_target)


def _reference_losses(agent: DDPG, o, o2, u, r):
    """baselines HER's critic and actor losses (per-worker means), from cloned parameters."""
    actor, critic = _params(agent.actor, grad=True), _params(agent.critic, grad=True)
    actor_t, critic_t = _params(agent.actor_target), _params(agent.critic_target)
    pi2 = MAX_U * torch.tanh(_run(actor_t, o2))
    q2 = _run(critic_t, torch.cat([o2, pi2 / MAX_U], 1))
    target = torch.clamp(r.view(-1, 1) + GAMMA * q2, -1.0 / (1.0 - GAMMA), 0.0)
    critic_loss = ((target - _run(critic, torch.cat([o, u / MAX_U], 1))) ** 2).mean()
    pi = MAX_U * torch.tanh(_run(actor, o))
    critic_frozen = [c.detach() for c in critic]
    actor_loss = -_run(critic_frozen, torch.cat([o, pi / MAX_U], 1)).mean() + ACTION_L2 * ((pi / MAX_U) ** 2).mean()
    return critic_loss, actor_loss, critic, actor


def _flat(grads) -> torch.Tensor:
    return torch.cat([g.reshape(-1) for g in grads])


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


def test_td_targets_match_independent_reference():
    agent = _agent()
    _perturb_targets(agent)
    _, o2, _, r = _batch()
    actor_t, critic_t = _params(agent.actor_target), _params(agent.critic_target)
    q2 = _run(critic_t, torch.cat([o2, torch.tanh(_run(actor_t, o2))], 1))
    expected = torch.clamp(r.view(-1, 1) + GAMMA * q2, -1.0 / (1.0 - GAMMA), 0.0)
    assert torch.all(expected < 0) and torch.all(expected > -1.0 / (1.0 - GAMMA))  # no clip hides gamma
    torch.testing.assert_close(agent.td_targets(o2, r), expected)


def test_update_losses_and_gradients_match_independent_reference():
    agent = _agent()
    _perturb_targets(agent)
    o, o2, u, r = _batch()
    critic_loss, actor_loss, critic, actor = _reference_losses(agent, o, o2, u, r)
    critic_grads = torch.autograd.grad(critic_loss, critic)
    actor_grads = torch.autograd.grad(actor_loss, actor)

    stats = agent.update(o, o2, u, r)
    torch.testing.assert_close(stats.critic_loss, critic_loss.detach())
    torch.testing.assert_close(stats.actor_loss, actor_loss.detach())
    torch.testing.assert_close(agent.critic.grad, _flat(critic_grads))
    torch.testing.assert_close(agent.actor.grad, _flat(actor_grads))


def test_workers_step_on_the_sum_of_per_worker_mean_gradients():
    """MpiAdam with scale_grad_by_procs=False: W workers' batch-mean gradients are summed."""
    agent = _agent(workers=2)
    o, o2, u, r = _batch(16)
    halves = [slice(0, 8), slice(8, 16)]
    expected_critic, expected_actor = 0, 0
    for h in halves:
        critic_loss, actor_loss, critic, actor = _reference_losses(agent, o[h], o2[h], u[h], r[h])
        expected_critic = expected_critic + _flat(torch.autograd.grad(critic_loss, critic))
        expected_actor = expected_actor + _flat(torch.autograd.grad(actor_loss, actor))
    agent.update(o, o2, u, r)
    torch.testing.assert_close(agent.critic.grad, expected_critic)
    torch.testing.assert_close(agent.actor.grad, expected_actor)


def test_bf16_update_runs_in_bf16_and_is_close_to_fp32():
    o, o2, u, r = _batch(64)
    fp32, bf16 = _agent("fp32", hidden=(128, 128)), _agent("bf16", hidden=(128, 128))
    a, b = fp32.update(o, o2, u, r), bf16.update(o, o2, u, r)
    # The hidden-to-hidden product is the one cast; a bf16 path that silently ran fp32 fails here.
    assert [w.dtype for w in bf16.critic.compute_weights] == [torch.float32, torch.bfloat16, torch.float32]
    assert not torch.equal(fp32.critic.grad, bf16.critic.grad)
    assert math.isclose(float(a.critic_loss), float(b.critic_loss), rel_tol=0.05)
    cos = torch.nn.functional.cosine_similarity(fp32.critic.grad, bf16.critic.grad, dim=0)
    assert float(cos) > 0.99


def test_adam_steps_are_baselines_mpi_adam_not_torch_adam():
    """Gradients near eps tell MpiAdam's eps placement from torch's; three steps check the bias correction."""
    net = FlatMLP([1, 1], torch.Generator().manual_seed(0))
    theta = net.flat.double().clone()
    grads = [torch.tensor([3e-8, -1e-8]), torch.tensor([1e-8, 2e-8]), torch.tensor([-2e-8, 5e-9])]
    lr, b1, b2, eps = 0.1, 0.9, 0.999, 1e-8
    opt = Adam(net, lr=lr)
    m = v = torch.zeros(2, dtype=torch.float64)
    for t, g in enumerate(grads, start=1):
        net.grad.copy_(g)
        opt.step()
        g = g.double()
        m, v = b1 * m + (1 - b1) * g, b2 * v + (1 - b2) * g * g
        theta = theta - lr * math.sqrt(1 - b2**t) / (1 - b1**t) * m / (v.sqrt() + eps)
    torch.testing.assert_close(net.flat, theta.float())
    torch_net = torch.nn.Parameter(torch.zeros(2))
    torch_adam = torch.optim.Adam([torch_net], lr=lr)
    for g in grads:
        torch_net.grad = g.clone()
        torch_adam.step()
    start = FlatMLP([1, 1], torch.Generator().manual_seed(0)).flat
    assert not torch.allclose(start + torch_net.detach(), net.flat, rtol=0, atol=1e-4)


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
    assert torch.equal(agent.td_targets(o2, torch.zeros(4)), torch.zeros(4, 1))
    agent.critic_target.biases[-1].fill_(-1e6)  # Q' huge negative: y clips to -1/(1-gamma)
    y = agent.td_targets(o2, torch.zeros(4))
    torch.testing.assert_close(y, torch.full((4, 1), -1.0 / (1.0 - gamma)))


def test_gamma_one_has_no_lower_clip():
    agent = _agent(gamma=1.0)
    assert agent.clip_return == math.inf
    agent.critic_target.biases[-1].fill_(-1e6)
    agent._prepare(agent.actor_target, agent.critic_target)
    y = agent.td_targets(torch.zeros(2, 6), -torch.ones(2))
    assert torch.all(y < -1e5) and torch.all(torch.isfinite(y))

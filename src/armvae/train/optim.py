"""Adam as torch's fused kernel, called without torch.optim's wrapper.

``torch.optim.Adam.step`` imports ``torch._dynamo`` (about a second) in every process, to mark
graph breaks for the compiler; a default-scale training job lasts a few seconds. ``FusedAdam``
calls the kernel that ``torch.optim.Adam(fused=True)`` calls, with its defaults, so the updates
are bit-identical (tests/test_training.py checks it step by step).
"""

from collections.abc import Iterable

import torch


class FusedAdam:
    """Adam (Kingma & Ba 2015) over ``params``: betas (0.9, 0.999), eps 1e-8, no weight decay."""

    def __init__(
        self,
        params: Iterable[torch.Tensor],
        lr: float,
        betas: tuple[float, float] = (0.9, 0.999),
        eps: float = 1e-8,
    ) -> None:
        self.params = list(params)
        self.lr, self.betas, self.eps = lr, betas, eps
        self.exp_avg = [torch.zeros_like(p) for p in self.params]
        self.exp_avg_sq = [torch.zeros_like(p) for p in self.params]
        # one step count per tensor, as the kernel expects (fp32, on the parameter's device)
        self.steps = [torch.zeros((), device=p.device) for p in self.params]

    def zero_grad(self) -> None:
        for p in self.params:
            p.grad = None

    @torch.no_grad()
    def step(self) -> None:
        """One update from the gradients of the last backward pass."""
        if any(p.grad is None for p in self.params):
            raise RuntimeError("FusedAdam.step: every parameter needs a gradient")
        torch._foreach_add_(self.steps, 1)
        torch._fused_adam_(
            self.params,
            [p.grad for p in self.params if p.grad is not None],
            self.exp_avg,
            self.exp_avg_sq,
            [],
            self.steps,
            lr=self.lr,
            beta1=self.betas[0],
            beta2=self.betas[1],
            weight_decay=0.0,
            eps=self.eps,
            amsgrad=False,
            maximize=False,
        )

    def state_dict(self) -> dict:
        return {"exp_avg": self.exp_avg, "exp_avg_sq": self.exp_avg_sq, "steps": self.steps}

    def load_state_dict(self, state: dict) -> None:
        for name, mine in self.state_dict().items():
            for target, value in zip(mine, state[name], strict=True):
                target.copy_(value)

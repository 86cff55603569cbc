"""The precision a run trains in (docs/method.md §5): bf16 autocast where the device computes it
fast, else fp32; the loss is reduced in fp32 either way."""

import torch

from ..model.autoencoder import Loss, Output, loss_terms


def pick_device() -> torch.device:
    return torch.device("cuda" if torch.cuda.is_available() else "cpu")


def fast_bf16(device: torch.device) -> bool:
    """Whether ``device`` computes bf16 matrix products fast: a CPU with AMX or AVX512-BF16
    (elsewhere oneDNN only emulates bf16, slower than fp32), or a CUDA device that computes bf16
    natively (compute capability 8 or more; older GPUs emulate it)."""
    if device.type == "cuda":
        return torch.cuda.is_bf16_supported(including_emulation=False)
    return torch.cpu._is_amx_tile_supported() or torch.cpu._is_avx512_bf16_supported()


def resolve_precision(precision: str, device: torch.device) -> str:
    """The precision a run trains in on ``device``: ``auto`` is bf16 where it is fast, else fp32."""
    if precision == "auto":
        return "bf16" if fast_bf16(device) else "fp32"
    return precision


def autocast(device: torch.device, precision: str) -> torch.autocast:
    """The context of a forward pass: bf16 autocast, or nothing for fp32."""
    return torch.autocast(device.type, dtype=torch.bfloat16, enabled=precision == "bf16")


def fp32_terms(batch: torch.Tensor, out: Output, loss: Loss) -> torch.Tensor:
    """The loss terms (``loss.terms`` order) reduced in fp32, whatever precision the forward pass
    ran in: squared errors, KL and the covariances all accumulate in fp32."""
    logvar = None if out.logvar is None else out.logvar.float()
    out = Output(out.reconstruction.float(), out.mu.float(), logvar, out.z.float())
    terms = loss_terms(batch, out, loss)
    return torch.stack([terms[t] for t in loss.terms])

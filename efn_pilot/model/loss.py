"""Training loss of the paper (eq. 1, reference section 2) and flow metrics, as pure functions."""
from __future__ import annotations

import torch
import torch.nn.functional as F

SCALE_WEIGHTS = (0.125, 0.25, 0.5)  # for scales 1/4, 1/2, 1
LABEL_CLIP_PX = 50.0  # default label clamp, px per component (train.yaml label_clip_px)


def _resize_like(gt: torch.Tensor, ref: torch.Tensor) -> torch.Tensor:
    """Bilinear resize of (B,C,H,W) to ref's spatial size; flow magnitudes are not rescaled (full-res px)."""
    if gt.shape[-2:] == ref.shape[-2:]:
        return gt
    return F.interpolate(gt, size=ref.shape[-2:], mode="bilinear", align_corners=False)


def multiscale_loss(
    outputs: list[torch.Tensor],
    gt_flow: torch.Tensor,
    valid: torch.Tensor | None = None,
    weights: tuple[float, ...] = SCALE_WEIGHTS,
    label_clip_px: float = LABEL_CLIP_PX,
    uncertainty_stop_grad: bool = False,
) -> tuple[torch.Tensor, dict[str, float]]:
    """Multi-scale L1 + self-supervised uncertainty term.

    outputs: per scale (B,4,h,w) [flow x, flow y, unc x, unc y]; gt_flow (B,2,H,W) px; valid (B,1,H,W) 0/1.
    label_clip_px: each gt component is clamped to +-this (keeps rare huge labels from dominating the L1).
    uncertainty_stop_grad: the paper's term |F - G| / sigma also pushes the flow, with weight 1/sigma, so pixels
    the network already gets right (small sigma) pull harder than the fast ones it gets wrong (measured on dev
    FlyingChairs at step 107000: per-pixel flow weight 1 + 1/sigma 2.96 under 10 px, 1.61 at 10-40 px, 1.27 over
    40 px; the pitfall of heteroscedastic losses that Seitzer et al. 2022 describe). True detaches the error in
    that term: sigma still learns the error, the flow gets the plain L1 weight everywhere. False is the paper's,
    and what training uses: from the same checkpoint and data stream, 2000 steps with True gave dev FlyingChairs
    3.448 / Middlebury 2.427 px, with False 3.441 / 2.394 (results/train/curve.json, unc_weight_probe.py).
    Returns the scalar loss (fp32) and a dict of its parts for logging.
    """
    gt = gt_flow.float().clamp(-label_clip_px, label_clip_px)
    total_l1 = gt.new_zeros(())
    total_unc = gt.new_zeros(())
    for w, out in zip(weights, outputs):
        out = out.float()
        g = _resize_like(gt, out)
        err = (out[:, :2] - g).abs()
        sigma = F.softplus(out[:, 2:] + 1e-3)
        unc_term = (err.detach() if uncertainty_stop_grad else err) / sigma + F.softplus(out[:, 2:])
        if valid is not None:
            m = _resize_like(valid.float(), out)
            m = (m > 0.99).float()
            denom = (m.sum() * 2).clamp_min(1.0)
            l1 = (err * m).sum() / denom
            un = (unc_term * m).sum() / denom
        else:
            l1 = err.mean()
            un = unc_term.mean()
        total_l1 = total_l1 + w * l1
        total_unc = total_unc + w * un
    loss = total_l1 + total_unc
    return loss, {"loss": float(loss.detach()), "l1": float(total_l1.detach()), "unc": float(total_unc.detach())}


def epe(pred_flow: torch.Tensor, gt_flow: torch.Tensor, valid: torch.Tensor | None = None) -> float:
    """Mean end-point error in px; pred (B,2,H,W) at the gt's resolution."""
    d = torch.linalg.vector_norm(pred_flow.float() - gt_flow.float(), dim=1)
    if valid is None:
        return float(d.mean())
    m = valid[:, 0] > 0.5
    return float(d[m].mean()) if bool(m.any()) else float("nan")

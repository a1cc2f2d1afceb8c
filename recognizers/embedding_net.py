"""The state-image CNN and the cosine triplet loss of the paper (Eqs. 1–2).

The paper's Fig. 6 is not in its text, so the layers are a plain VGG-style guess sized to
its parameter count: three 3×3 convolutions (width w, 2w, 4w), the first two followed by
2×2 pooling (pooling early keeps the convolutions cheap on 2 CPU cores), then one dense
layer to the 512-d embedding. Each ReLU comes after its pooling: max and ReLU commute,
so outputs and gradients are bit for bit those of ReLU-then-pool, with a quarter of the
ReLU work (a width-8 training step on 24-row inputs: 97 → 74 ms on one AVX2 core).
At w = 32 that is 2,452,480 trainable parameters (the paper: 2,462,912); `width` scales
it for quick runs.
"""

from __future__ import annotations

import torch
from torch import nn

from recognizers.state_image import COLUMNS, ROWS


class StateImageNet(nn.Module):
    """State image (batch × rows × 50; 12 rows, 24 with their rates of change) →
    embedding (batch × `embedding_dim`)."""

    def __init__(self, width: int = 32, embedding_dim: int = 512, rows: int = ROWS,
                 columns: int = COLUMNS) -> None:
        super().__init__()
        w = width
        self.features = nn.Sequential(
            nn.Conv2d(1, w, 3, padding=1), nn.MaxPool2d(2), nn.ReLU(),
            nn.Conv2d(w, 2 * w, 3, padding=1), nn.MaxPool2d(2), nn.ReLU(),
            nn.Conv2d(2 * w, 4 * w, 3, padding=1), nn.ReLU(),
            nn.Flatten(),
        )
        flat = 4 * w * (rows // 4) * (columns // 4)
        self.embed = nn.Linear(flat, embedding_dim)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.embed(self.features(x.unsqueeze(1)))


def count_parameters(model: nn.Module) -> int:
    return sum(p.numel() for p in model.parameters() if p.requires_grad)


def cosine_distance(x: torch.Tensor, y: torch.Tensor) -> torch.Tensor:
    """Eq. 2: d(x, y) = 1 − x̂·ŷ, row-wise."""
    return 1.0 - nn.functional.cosine_similarity(x, y, dim=-1, eps=1e-8)


def triplet_loss(anchor: torch.Tensor, positive: torch.Tensor, negative: torch.Tensor,
                 margin: float = 0.2) -> torch.Tensor:
    """Eq. 1, averaged over the batch: max(0, d(a, p) − d(a, n) + α)."""
    gap = cosine_distance(anchor, positive) - cosine_distance(anchor, negative) + margin
    return torch.clamp(gap, min=0.0).mean()

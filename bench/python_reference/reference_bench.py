#!/usr/bin/python3
"""The Python peer of `stitchlab-bench planner`, run on the same machine in the same session.

CleanDiffuser cannot be installed here (no PyPI), so its three planners are written out below in
CleanDiffuser's own module structure (JannerUNet1d, DiT1d, the released EqNet1d), on Debian's
python3-torch 1.13: the same LibTorch library and the same BLAS as the C++ bench. The parameter
counts are checked against the reference values (docs/spec.md §3) before anything is timed.

The timed loops are the C++ bench's: state_dim 2, horizon 128; a train step is forward, ε-target
loss of the continuous cosine VP process, backward and AdamW at batch 64; a forward call is one
denoiser evaluation at batch 50 under torch.inference_mode(). Output: one JSON object per line,
{"model", "threads", "train", "forward"}, which `stitchlab-bench planner --reference FILE` reads.

    /usr/bin/python3 bench/python_reference/reference_bench.py --repetitions 3 > /tmp/py.jsonl
"""

import argparse
import json
import math
import statistics
import sys
import time

import torch
import torch.nn as nn
import torch.nn.functional as F

STATE_DIM, HORIZON, TRAIN_BATCH, FORWARD_BATCH = 2, 128, 64, 50


class SinusoidalEmbedding(nn.Module):
    def __init__(self, dim):
        super().__init__()
        self.dim = dim

    def forward(self, x):
        half = self.dim // 2
        scale = math.log(10000) / (half - 1)
        freq = torch.exp(torch.arange(half, device=x.device) * -scale)
        angle = x[:, None] * freq[None, :]
        return torch.cat((angle.sin(), angle.cos()), dim=-1)


# --- JannerUNet1d -------------------------------------------------------------------------------


class Conv1dBlock(nn.Module):
    def __init__(self, c_in, c_out, k):
        super().__init__()
        self.block = nn.Sequential(nn.Conv1d(c_in, c_out, k, padding=k // 2),
                                   nn.GroupNorm(8, c_out), nn.Mish())

    def forward(self, x):
        return self.block(x)


class ResidualBlock(nn.Module):
    def __init__(self, c_in, c_out, emb_dim, k=5):
        super().__init__()
        self.block1 = Conv1dBlock(c_in, c_out, k)
        self.block2 = Conv1dBlock(c_out, c_out, k)
        self.emb_mlp = nn.Sequential(nn.Mish(), nn.Linear(emb_dim, c_out))
        self.skip = nn.Conv1d(c_in, c_out, 1) if c_in != c_out else nn.Identity()

    def forward(self, x, emb):
        out = self.block1(x) + self.emb_mlp(emb)[..., None]
        return self.block2(out) + self.skip(x)


class JannerUNet1d(nn.Module):
    def __init__(self, x_dim, model_dim=64, emb_dim=64, dim_mult=(1, 2, 2, 2), k=5):
        super().__init__()
        dims = [x_dim] + [model_dim * m for m in torch.tensor(dim_mult).cumprod(0).tolist()]
        in_out = list(zip(dims[:-1], dims[1:]))
        self.map_noise = SinusoidalEmbedding(emb_dim)
        self.map_emb = nn.Sequential(nn.Linear(emb_dim, model_dim * 4), nn.Mish(),
                                     nn.Linear(model_dim * 4, model_dim))
        self.downs, self.ups = nn.ModuleList(), nn.ModuleList()
        for i, (c_in, c_out) in enumerate(in_out):
            last = i == len(in_out) - 1
            self.downs.append(nn.ModuleList([
                ResidualBlock(c_in, c_out, model_dim, k), ResidualBlock(c_out, c_out, model_dim, k),
                nn.Conv1d(c_out, c_out, 3, 2, 1) if not last else nn.Identity()]))
        mid = dims[-1]
        self.mid1 = ResidualBlock(mid, mid, model_dim, k)
        self.mid2 = ResidualBlock(mid, mid, model_dim, k)
        for c_in, c_out in reversed(in_out[1:]):
            self.ups.append(nn.ModuleList([
                ResidualBlock(c_out * 2, c_in, model_dim, k), ResidualBlock(c_in, c_in, model_dim, k),
                nn.ConvTranspose1d(c_in, c_in, 4, 2, 1)]))
        self.final = nn.Sequential(Conv1dBlock(model_dim, model_dim, 5),
                                   nn.Conv1d(model_dim, x_dim, 1))

    def forward(self, x, t):
        emb = self.map_emb(self.map_noise(t))
        x = x.permute(0, 2, 1)
        skips = []
        for block1, block2, down in self.downs:
            x = block2(block1(x, emb), emb)
            skips.append(x)
            x = down(x)
        x = self.mid2(self.mid1(x, emb), emb)
        for block1, block2, up in self.ups:
            x = torch.cat((x, skips.pop()), dim=1)
            x = up(block2(block1(x, emb), emb))
        return self.final(x).permute(0, 2, 1)


# --- DiT1d ----------------------------------------------------------------------------------------


def modulate(x, shift, scale):
    return x * (1 + scale.unsqueeze(1)) + shift.unsqueeze(1)


class DiTBlock(nn.Module):
    def __init__(self, d, heads):
        super().__init__()
        self.norm1 = nn.LayerNorm(d, elementwise_affine=False, eps=1e-6)
        self.attn = nn.MultiheadAttention(d, heads, batch_first=True)
        self.norm2 = nn.LayerNorm(d, elementwise_affine=False, eps=1e-6)
        self.mlp = nn.Sequential(nn.Linear(d, 4 * d), nn.GELU(approximate="tanh"),
                                 nn.Linear(4 * d, d))
        self.adaLN_modulation = nn.Sequential(nn.SiLU(), nn.Linear(d, 6 * d))

    def forward(self, x, c):
        shift1, scale1, gate1, shift2, scale2, gate2 = self.adaLN_modulation(c).chunk(6, dim=1)
        h = modulate(self.norm1(x), shift1, scale1)
        x = x + gate1.unsqueeze(1) * self.attn(h, h, h)[0]
        h = modulate(self.norm2(x), shift2, scale2)
        return x + gate2.unsqueeze(1) * self.mlp(h)


class DiT1d(nn.Module):
    def __init__(self, x_dim, d_model=256, n_heads=4, depth=8, emb_dim=128):
        super().__init__()
        self.x_proj = nn.Linear(x_dim, d_model)
        self.map_noise = SinusoidalEmbedding(emb_dim)
        self.t_emb = nn.Sequential(nn.Linear(emb_dim, d_model), nn.Mish(),
                                   nn.Linear(d_model, d_model), nn.Mish())
        self.pos = SinusoidalEmbedding(d_model)
        self.blocks = nn.ModuleList([DiTBlock(d_model, n_heads) for _ in range(depth)])
        self.final_norm = nn.LayerNorm(d_model, elementwise_affine=False, eps=1e-6)
        self.final_modulation = nn.Sequential(nn.SiLU(), nn.Linear(d_model, 2 * d_model))
        self.head = nn.Linear(d_model, x_dim)

    def forward(self, x, t):
        x = self.x_proj(x) + self.pos(torch.arange(x.shape[1], device=x.device))[None]
        c = self.t_emb(self.map_noise(t))
        for block in self.blocks:
            x = block(x, c)
        shift, scale = self.final_modulation(c).chunk(2, dim=1)
        return self.head(modulate(self.final_norm(x), shift, scale))


# --- EqNet1d (as released) ------------------------------------------------------------------------


class ChannelLayerNorm(nn.Module):
    def __init__(self, c, eps=1e-5):
        super().__init__()
        self.eps = eps
        self.g = nn.Parameter(torch.ones(1, c, 1))
        self.b = nn.Parameter(torch.zeros(1, c, 1))

    def forward(self, x):
        var = torch.var(x, dim=1, unbiased=False, keepdim=True)
        mean = torch.mean(x, dim=1, keepdim=True)
        return (x - mean) / (var + self.eps).sqrt() * self.g + self.b


class EqBlock(nn.Module):
    def __init__(self, c_in, c_out, k, emb_dim, final=False):
        super().__init__()
        pad = (k - 1) // 2
        self.final = final
        self.conv1 = nn.Conv1d(c_in, c_out, k, padding=pad, padding_mode="replicate")
        self.conv2 = nn.Conv1d(c_out, c_out, k, padding=pad, padding_mode="replicate")
        self.emb = nn.Sequential(nn.Mish(), nn.Linear(emb_dim, c_out))
        if final:
            self.scale = nn.Parameter(torch.randn(1))
            self.bias = nn.Parameter(torch.randn(1))
        else:
            self.norm1, self.norm2 = ChannelLayerNorm(c_out), ChannelLayerNorm(c_out)
        self.skip = c_in == c_out

    def forward(self, x, emb):
        out = self.conv1(x)
        if not self.final:
            out = F.mish(self.norm1(out))
        out = self.conv2(out + self.emb(emb)[..., None])
        out = out * self.scale + self.bias if self.final else F.mish(self.norm2(out))
        return out + x if self.skip else out


class EqNet1d(nn.Module):
    def __init__(self, x_dim, channels=256, depth=15, ker=10, emb_dim=64):
        super().__init__()
        self.map_noise = SinusoidalEmbedding(emb_dim)
        self.time_mlp = nn.Sequential(nn.Linear(emb_dim, 4 * emb_dim), nn.Mish(),
                                      nn.Linear(4 * emb_dim, emb_dim))
        kernels = [3] + [3 + 2 * (i // ker) for i in range(1, depth + 1)]
        kernels.append(kernels[-1])
        blocks = []
        for i, k in enumerate(kernels):
            first, last = i == 0, i == len(kernels) - 1
            blocks.append(EqBlock(x_dim if first else channels, x_dim if last else channels, k,
                                  emb_dim, final=last))
        self.blocks = nn.ModuleList(blocks)

    def forward(self, x, t):
        emb = self.time_mlp(self.map_noise(t))
        x = x.permute(0, 2, 1)
        for block in self.blocks:
            x = block(x, emb)
        return x.permute(0, 2, 1)


# --- Timing ---------------------------------------------------------------------------------------

MODELS = [
    # name as the C++ bench prints it, constructor, reference parameter count (docs/spec.md §3).
    ("U-Net 64 x(1,2,4,8)", lambda: JannerUNet1d(STATE_DIM), 15.78e6),
    ("DiT 256x8, 4 heads, E 128", lambda: DiT1d(STATE_DIM), 9.72e6),
    ("Eq-Net 256/15/10", lambda: EqNet1d(STATE_DIM), 8.00e6),
]


def cosine_alpha_sigma(t, s=0.008):
    alpha = torch.cos((t + s) / (1 + s) * math.pi / 2) / math.cos(s / (1 + s) * math.pi / 2)
    return alpha, (1 - alpha ** 2).clamp_min(0).sqrt()


def rate(repetitions, per_run, run):
    run()  # warm-up
    rates = []
    for _ in range(repetitions):
        start = time.perf_counter()
        for _ in range(per_run):
            run()
        rates.append(per_run / (time.perf_counter() - start))
    return statistics.median(rates)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repetitions", type=int, default=3)
    parser.add_argument("--train-steps", type=int, default=3)
    parser.add_argument("--forward-calls", type=int, default=5)
    parser.add_argument("--only", default="")
    args = parser.parse_args()
    for name, make, reference_parameters in MODELS:
        if not name.startswith(args.only):
            continue
        torch.manual_seed(0)
        model = make()
        parameters = sum(p.numel() for p in model.parameters())
        if abs(parameters / reference_parameters - 1) > 0.005:
            sys.exit(f"{name}: {parameters} parameters, reference {reference_parameters:.0f}")
        optimizer = torch.optim.AdamW(model.parameters(), lr=2e-4, weight_decay=1e-5)
        x0 = torch.randn(TRAIN_BATCH, HORIZON, STATE_DIM) * 0.5
        noisy = torch.randn(FORWARD_BATCH, HORIZON, STATE_DIM)
        t_forward = torch.full((FORWARD_BATCH,), 0.5)

        def train_step():
            optimizer.zero_grad()
            t = torch.rand(TRAIN_BATCH) * (0.9946 - 1e-3) + 1e-3
            alpha, sigma = cosine_alpha_sigma(t)
            eps = torch.randn_like(x0)
            x_t = alpha[:, None, None] * x0 + sigma[:, None, None] * eps
            loss = (model(x_t, t) - eps).square().mean()
            loss.backward()
            optimizer.step()

        def forward_call():
            with torch.inference_mode():
                model(noisy, t_forward)

        for threads in (1, 2):
            torch.set_num_threads(threads)
            model.train()
            train = rate(args.repetitions, args.train_steps, train_step)
            model.eval()
            forward = rate(args.repetitions, args.forward_calls, forward_call)
            print(json.dumps({"model": name, "threads": threads, "parameters": parameters,
                              "train": round(train, 4), "forward": round(forward, 4)}), flush=True)


if __name__ == "__main__":
    main()

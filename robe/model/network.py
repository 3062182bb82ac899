"""The cloth dynamics model F(G, a) = predicted displacement of every node (paper Sec. III-B).

A GNS-style encoder / processor / decoder (after learning_to_simulate and meshgraphnets),
node latent width H, edge latent width H_e (`ModelConfig.hidden`, `.edge_width`):

    node encoder   x_n (M, F) -> h (M, H)             MLP + LayerNorm
    edge encoder   e_n (E, D + 1) -> e (E, H_e)       MLP + LayerNorm
    processor      `steps` unshared interaction blocks, each
                       e_ij <- e_ij + edge_mlp([e_ij, h_j, h_i])   (H_e + 2H -> H_e) + LayerNorm
                       h_i  <- h_i  + node_mlp([h_i, sum_j e_ij])  (H + H_e -> H) + LayerNorm
                   with j = edge_index[0] the sender, i = edge_index[1] the receiver, and
                   the sum over the updated latents of i's incoming edges
    decoder        h (M, H) -> normalised displacement (M, D)     MLP, no LayerNorm

Features (D = 2 for the main 2D model, 3 for the 3D variant; see `robe.data.graph.build_graph`):
    x (M, D + 4): [node position (D), action (4) = grasp xy, release xy], the action repeated
        on every node; the node input is x mapped linearly by `robe.model.features`
        (F = D + 4 "absolute", the paper's; F = D + 2 "relative", seen from the grasp);
    edge_attr (E, D + 1): [pos_i - pos_j (D), |pos_i - pos_j| (1)];
    y (M, D): displacement from the initial to the final cloud, metres.
Inputs and targets are standardised per feature with training-set statistics held in
buffers (x_mean/x_std, e_mean/e_std, y_mean/y_std), so a saved model carries them and they
follow `.to()`. `forward` returns the normalised prediction (the training loss compares it
with the normalised target); `predict` and `predict_actions` return metres.

Cheaper computation, each measured in `bench/model.py` (figures in docs/model.md):
    * factorised edge input: the edge MLP's first layer on [e_ij, h_j, h_i] is
      W_e e_ij + (W_s h)_j + (W_r h + b)_i, so the E x (H_e + 2H) x H_e product becomes
      E x H_e x H_e plus N x 2H x H_e and one `embedding_bag` gather (E ~ 4.3 N). Same
      parameters and function as the concatenation (`ModelConfig.factorised=False`).
    * narrow edges: the edge latents, which cost per edge, are narrower than the node
      latents (default H = 64, H_e = 16, 2-layer MLPs), about 14x fewer multiply-adds than
      the reference size (H = 128 everywhere, 3-layer MLPs) at the same validation loss on
      the benchmark's task.
    * an inference path (no autograd): `embedding_bag` sums for gathers and aggregation,
      intermediates reused in place; same function as the training path.
    * `predict_actions`: B candidate actions on one graph, with the edge encoder, the first
      step's W_e e, the node encoder's W_p pos + b, the topology and the rearranged weights
      computed once; each action adds its own W_a a (one vector per candidate).

Saving and loading: ``robe.model.files`` (one model's file format) and
``robe.model.loading`` (a model file of either kind).
"""

from __future__ import annotations

import itertools
from dataclasses import asdict, dataclass, field, fields
from typing import Any

import torch
import torch.nn.functional as F
from torch import Tensor, nn
from torch_geometric.data import Data

from robe.data.graph import ACTION_DIM, GraphSettings
from robe.model.features import FEATURES, feature_map, feature_size


@dataclass(frozen=True)
class ModelConfig:
    """Size and compute strategy of the network.

    graph: how its graphs are built (``robe.data.graph.GraphSettings``): D, and ``extra``.
    hidden: node latent width H (and the hidden width of the node MLPs and the decoder).
    edge_hidden: edge latent width H_e (and the hidden width of the edge MLPs); None means
        the same as hidden.
    mlp_layers: linear layers per MLP (2 = Linear-ReLU-Linear; the reference used 3).
    steps: message-passing steps (interaction blocks, unshared weights; paper: 4).
    factorised: compute the edge MLP's first layer per node and gather (True), or per edge
        on [e_ij, h_j, h_i] (False, the reference way): same parameters and function.
    features: the node input, "absolute" or "relative" (``robe.model.features``).

    The default (hidden 64, edge_hidden 16, 2-layer MLPs, 4 steps, factorised) trains about
    15x faster per graph than `reference()` on one core and reached the same validation
    loss within seed noise on the benchmark's task; see `bench/model.py`.
    """

    graph: GraphSettings = field(default_factory=GraphSettings)
    hidden: int = 64
    edge_hidden: int | None = 16
    mlp_layers: int = 2
    steps: int = 4
    factorised: bool = True
    features: str = "absolute"

    def __post_init__(self) -> None:
        if self.features not in FEATURES:
            raise ValueError(f"features must be one of {FEATURES}, got {self.features!r}")
        if min(self.hidden, self.edge_width, self.mlp_layers, self.steps) < 1:
            raise ValueError("hidden, edge_hidden, mlp_layers and steps must be positive")

    @property
    def dim(self) -> int:  # of positions and displacements, 2 or 3
        return self.graph.dim

    @property
    def edge_width(self) -> int:
        """Edge latent width H_e (edge_hidden, or hidden when that is None)."""
        return self.hidden if self.edge_hidden is None else self.edge_hidden

    @property
    def node_in(self) -> int:
        """Node input size F (D + 4 absolute, D + 2 relative)."""
        return feature_size(self.features, self.dim, self.extra)

    @property
    def extra(self) -> int:
        """Per-node columns of x after the action (``robe.data.graph.node_context``)."""
        return self.graph.context_size

    @property
    def edge_in(self) -> int:
        """Edge feature size, D + 1."""
        return self.dim + 1

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> ModelConfig:
        unknown = set(d) - {f.name for f in fields(cls)}
        if unknown:
            raise ValueError(f"unknown ModelConfig keys: {sorted(unknown)}")
        if isinstance(d.get("graph"), dict):  # as to_dict writes it
            d = {**d, "graph": GraphSettings.from_dict(d["graph"])}
        return cls(**d)

    @classmethod
    def reference(cls) -> ModelConfig:
        """The reference code's size: hidden 128, 3-layer MLPs, 4 steps, concatenated edge
        input (plus our normalisation and LayerNorm), for comparison."""
        return cls(hidden=128, edge_hidden=None, mlp_layers=3, steps=4, factorised=False)


class MLP(nn.Module):
    """`layers` linear layers with ReLU between them, optionally LayerNorm on the output.

    Input (..., n_in), hidden layers of width `hidden`, output (..., n_out).
    """

    def __init__(self, n_in: int, hidden: int, n_out: int, layers: int, layer_norm: bool):
        super().__init__()
        dims = [n_in] + [hidden] * (layers - 1) + [n_out]
        self.linears = nn.ModuleList(nn.Linear(a, b) for a, b in itertools.pairwise(dims))
        self.norm = nn.LayerNorm(n_out) if layer_norm else None

    @property
    def first(self) -> nn.Linear:
        return self.linears[0]

    def forward(self, x: Tensor) -> Tensor:
        return self.tail(self.first(x))

    def tail(self, z: Tensor, inplace: bool = False) -> Tensor:
        """Everything after the first linear layer, given its output `z` (..., hidden).
        `inplace` lets the ReLUs overwrite `z` and the intermediates (inference only)."""
        for lin in self.linears[1:]:
            z = lin(z.relu_() if inplace else torch.relu(z))
        return z if self.norm is None else self.norm(z)


@dataclass(frozen=True)
class Topology:
    """Index tensors of one (possibly batched) graph's edges, built once per forward.

    src, dst: (E,) sender j = edge_index[0] and receiver i = edge_index[1].
    pair: (E, 2) rows [2 j, 2 i + 1] of the node projections viewed as (2N, H_e), so that
        one `embedding_bag` sum gathers (W_s h)_j + (W_r h + b)_i.
    by_dst, offsets: (E,) edges sorted by receiver and (N,) where each receiver's run
        starts, for the inference path's `embedding_bag` sum of incoming edges (None when
        not built).
    """

    src: Tensor
    dst: Tensor
    pair: Tensor
    by_dst: Tensor | None = None
    offsets: Tensor | None = None

    @classmethod
    def of(cls, edge_index: Tensor, num_nodes: int, inference: bool = False) -> Topology:
        src, dst = edge_index[0], edge_index[1]
        pair = torch.stack([2 * src, 2 * dst + 1], dim=1)
        if not inference:
            return cls(src, dst, pair)
        counts = torch.bincount(dst, minlength=num_nodes)
        offsets = torch.zeros_like(counts)
        offsets[1:] = counts.cumsum(0)[:-1]
        return cls(src, dst, pair, torch.argsort(dst, stable=True), offsets)


def _add_broadcast(out: Tensor, x: Tensor) -> Tensor:
    """out += x in place, where out (c * R, C) stacks c copies of the rows of x (R, C)."""
    if out.numel():
        out.view(-1, *x.shape).add_(x)
    return out


@dataclass(frozen=True)
class BlockWeights:
    """An interaction block's weights rearranged for the inference path (views and small
    concatenations, made once per call): sr (2 H_e, H) = [W_s; W_r] and sr_bias (2 H_e) =
    [0, b] for the per-node projections, e_t (H_e, H_e) = W_e^T, node_h (H, H) and
    node_agg_t (H_e, H) the node MLP's first layer split into its h and aggregate columns."""

    sr: Tensor
    sr_bias: Tensor
    e_t: Tensor
    node_h: Tensor
    node_agg_t: Tensor


class InteractionBlock(nn.Module):
    """One message-passing step with residuals on edges and nodes.

    edge_mlp input (H_e + 2H): [e_ij (H_e), h_j sender (H), h_i receiver (H)] -> hidden H_e
        -> H_e, LayerNorm; e_ij <- e_ij + edge_mlp(...).
    node_mlp input (H + H_e): [h_i (H), sum over incoming edges of the updated e_ij (H_e)]
        -> hidden H -> H, LayerNorm; h_i <- h_i + node_mlp(...).
    The first linear layer of edge_mlp, W = [W_e | W_s | W_r] (column blocks), is applied to
    the concatenation per edge, or factorised as W_e e_ij + (W_s h)_j + (W_r h + b)_i.
    """

    def __init__(self, hidden: int, edge_hidden: int, layers: int):
        super().__init__()
        self.hidden, self.edge_hidden = hidden, edge_hidden
        self.edge_mlp = MLP(edge_hidden + 2 * hidden, edge_hidden, edge_hidden, layers, True)
        self.node_mlp = MLP(hidden + edge_hidden, hidden, hidden, layers, True)

    def _split_first(self) -> tuple[Tensor, Tensor, Tensor]:
        """(W_e (H_e, H_e), [W_s; W_r] (2 H_e, H), [0, b] (2 H_e)) of the edge MLP's first layer."""
        lin, he, hn = self.edge_mlp.first, self.edge_hidden, self.hidden
        w = lin.weight
        w_sr = torch.cat([w[:, he : he + hn], w[:, he + hn :]])
        return w[:, :he], w_sr, torch.cat([torch.zeros_like(lin.bias), lin.bias])

    def forward(
        self, h: Tensor, e: Tensor, topo: Topology, factorised: bool = True
    ) -> tuple[Tensor, Tensor]:
        """(h (N, H), e (E, H_e)) -> updated (h, e); the autograd path (training)."""
        if factorised:
            w_e, w_sr, b_sr = self._split_first()
            p = F.linear(h, w_sr, b_sr)  # (N, 2 H_e): [(W_s h)_n, (W_r h + b)_n]
            z = F.embedding_bag(topo.pair, p.view(-1, self.edge_hidden), mode="sum")
            z = z + F.linear(e, w_e)
        else:
            hj, hi = h.index_select(0, topo.src), h.index_select(0, topo.dst)
            z = self.edge_mlp.first(torch.cat([e, hj, hi], dim=1))
        e = e + self.edge_mlp.tail(z)
        agg = h.new_zeros(h.shape[0], e.shape[1]).index_add(0, topo.dst, e)
        return h + self.node_mlp(torch.cat([h, agg], dim=1)), e

    def inference_weights(self) -> BlockWeights:
        w_e, w_sr, b_sr = self._split_first()
        w_n = self.node_mlp.first.weight
        return BlockWeights(w_sr, b_sr, w_e.t(), w_n[:, : self.hidden], w_n[:, self.hidden :].t())

    def infer(
        self,
        h: Tensor,
        e: Tensor,
        topo: Topology,
        w: BlockWeights,
        ze: Tensor | None = None,
    ) -> tuple[Tensor, Tensor]:
        """The factorised forward without autograd, in fewer memory passes: one
        `embedding_bag` per gather and per aggregation, intermediates reused in place.

        `h` (c N, H) may hold c copies of a graph whose edges `e` (E, H_e) are given once
        (predict_actions' first step; then `ze` = W_e e, precomputed, is broadcast too);
        `topo` indexes the c copies. Returns (h (c N, H), e (c E, H_e)).
        """
        p = F.linear(h, w.sr, w.sr_bias)
        z = F.embedding_bag(topo.pair, p.view(-1, self.edge_hidden), mode="sum")
        if ze is not None:
            _add_broadcast(z, ze)
        elif e.shape[0] == z.shape[0]:
            z.addmm_(e, w.e_t)
        else:
            _add_broadcast(z, e @ w.e_t)
        e = _add_broadcast(self.edge_mlp.tail(z, inplace=True), e)
        agg = F.embedding_bag(topo.by_dst, e, topo.offsets, mode="sum")
        u = F.linear(h, w.node_h, self.node_mlp.first.bias).addmm_(agg, w.node_agg_t)
        return self.node_mlp.tail(u, inplace=True).add_(h), e


class ClothDynamics(nn.Module):
    """Encoder / processor / decoder GNN over cloth graphs; see the module docstring.

    forward(data) -> normalised displacement (M, D), for training (`loss`).
    predict(data) -> displacement in metres (M, D).
    predict_actions(graph, actions (B, 4)) -> displacement in metres (B, M, D).
    Without autograd (inference mode, no_grad) a factorised model takes a faster path that
    computes the same function (`InteractionBlock.infer`).
    """

    x_mean: Tensor
    x_std: Tensor
    e_mean: Tensor
    e_std: Tensor
    y_mean: Tensor
    y_std: Tensor

    def __init__(self, config: ModelConfig = ModelConfig()):
        super().__init__()
        self.config = c = config
        self.graph = c.graph  # how its graphs are built
        h, he, n = c.hidden, c.edge_width, c.mlp_layers
        self.node_encoder = MLP(c.node_in, h, h, n, layer_norm=True)
        self.edge_encoder = MLP(c.edge_in, he, he, n, layer_norm=True)
        self.blocks = nn.ModuleList(InteractionBlock(h, he, n) for _ in range(c.steps))
        self.decoder = MLP(h, h, c.dim, n, layer_norm=False)
        for name, size in (("x", c.node_in), ("e", c.edge_in), ("y", c.dim)):
            self.register_buffer(f"{name}_mean", torch.zeros(size))
            self.register_buffer(f"{name}_std", torch.ones(size))
        # Derived from the config, so not saved: (F, D + 4) raw [pos, action] -> node input.
        fmap = torch.as_tensor(feature_map(c.features, c.dim, c.extra), dtype=torch.float32)
        self.register_buffer("feature_map", fmap, persistent=False)

    # --- normalisation -------------------------------------------------------------------

    def set_normalisation(self, stats: dict[str, Any]) -> None:
        """Load per-feature statistics of one mode in `normalisation_stats`' format:
        {"x": {"mean": [D + 4], "std": [D + 4]}, "edge_attr": {... [D + 1]}, "y": {... [D]}};
        other keys are ignored. Stds are floored at 1e-6."""
        for key, name in (("x", "x"), ("edge_attr", "e"), ("y", "y")):
            for moment in ("mean", "std"):
                buf = getattr(self, f"{name}_{moment}")
                value = torch.as_tensor(stats[key][moment], dtype=buf.dtype, device=buf.device)
                if value.shape != buf.shape:
                    raise ValueError(
                        f"stats[{key!r}][{moment!r}] has shape {tuple(value.shape)}, "
                        f"the model expects {tuple(buf.shape)} (dim={self.config.dim})"
                    )
                buf.copy_(value.clamp_min(1e-6) if moment == "std" else value)

    def normalise_target(self, y: Tensor) -> Tensor:
        """Displacement in metres (..., D) -> normalised target."""
        return (y - self.y_mean) / self.y_std

    def denormalise(self, y_n: Tensor) -> Tensor:
        """Normalised prediction (..., D) -> displacement in metres."""
        return y_n * self.y_std + self.y_mean

    # --- network -------------------------------------------------------------------------

    def _fast(self) -> bool:
        return self.config.factorised and not torch.is_grad_enabled()

    def _process(
        self,
        h: Tensor,
        e: Tensor,
        topo: Topology,
        ze: Tensor | None = None,
        weights: list[BlockWeights] | None = None,
        trace: list[tuple[Tensor, Tensor]] | None = None,
    ) -> Tensor:
        """Node latents (N, H), edge latents (E, H_e) -> normalised displacement (N, D).
        `trace`, if given, receives (h, e) after every step."""
        if not self._fast():
            for block in self.blocks:
                h, e = block(h, e, topo, self.config.factorised)
                if trace is not None:
                    trace.append((h, e))
            return self.decoder(h)
        weights = weights or [block.inference_weights() for block in self.blocks]
        for k, (block, w) in enumerate(zip(self.blocks, weights, strict=True)):
            h, e = block.infer(h, e, topo, w, ze if k == 0 else None)
            if trace is not None:
                trace.append((h, e))
        return self.decoder.tail(self.decoder.first(h), inplace=True)

    def _encode(self, data: Data) -> tuple[Tensor, Tensor, Topology]:
        x_n = (data.x @ self.feature_map.T - self.x_mean) / self.x_std
        e_n = (data.edge_attr - self.e_mean) / self.e_std
        topo = Topology.of(data.edge_index, data.num_nodes, inference=self._fast())
        return self.node_encoder(x_n), self.edge_encoder(e_n), topo

    def forward(self, data: Data) -> Tensor:
        """Normalised displacement (M, D) of every node of `data` (one graph or a batch)."""
        return self._process(*self._encode(data))

    def latents(self, data: Data) -> list[tuple[Tensor, Tensor]]:
        """(node latents (M, H), edge latents (E, H_e)) after the encoders and after every
        message-passing step: steps + 1 pairs (for inspection and tests)."""
        h, e, topo = self._encode(data)
        trace = [(h, e)]
        self._process(h, e, topo, trace=trace)
        return trace

    def loss(self, data: Data) -> Tensor:
        """MSE between the normalised prediction and the normalised target `data.y`."""
        return F.mse_loss(self(data), self.normalise_target(data.y))

    def predict(self, data: Data) -> Tensor:
        """Displacement in metres (M, D) of `data` (on the model's device), without
        autograd."""
        with torch.inference_mode():
            return self.denormalise(self(data))

    def predict_actions(self, graph: Data, actions: Tensor, chunk: int | None = None) -> Tensor:
        """Displacements in metres (B, M, D) of one graph under B candidate actions (B, 4).

        Equal (to float rounding) to `predict` on `graph` with its action replaced by each
        row; `graph`'s own action (x[:, D:]) is ignored. Computed once for all candidates:
        the edge encoder, the first step's W_e e, the node encoder's position term
        W_p pos + b, the topology and the rearranged weights; each candidate adds its own
        W_a a. The candidates then go through the processor `chunk` at a time as one graph
        of `chunk` disjoint copies. chunk=None: all at once on a GPU, one at a time on the
        CPU (on one core bigger chunks measured no faster: they fall out of cache).
        """
        c = self.config
        dev, dt = self.x_mean.device, self.x_mean.dtype
        actions = torch.as_tensor(actions, dtype=dt, device=dev)
        if actions.ndim != 2 or actions.shape[1] != ACTION_DIM:
            raise ValueError(f"actions must have shape (B, {ACTION_DIM}), got {actions.shape}")
        if chunk is None:
            chunk = len(actions) if dev.type == "cuda" else 1
        n, d, chunk = graph.num_nodes, c.dim, max(1, chunk)
        with torch.inference_mode():
            # The first layer on normalised features (x P^T + a Q^T - m) / s: per graph the
            # position part less m, per candidate the action part, each normalised first as in
            # training (folding m / s into the bias cancels terms of 1e5 for a column whose s
            # is 1e-6, and their rounding then follows the CPU's BLAS kernel).
            lin = self.node_encoder.first
            fmap = self.feature_map
            # Per graph: the position and any per-node columns after the action.
            static = torch.cat([graph.x[:, :d], graph.x[:, d + ACTION_DIM :]], dim=1).to(dev)
            fixed = torch.cat([fmap[:, :d], fmap[:, d + ACTION_DIM :]], dim=1)
            z_pos = F.linear((static @ fixed.T - self.x_mean) / self.x_std, lin.weight, lin.bias)
            z_act = F.linear(actions @ fmap[:, d : d + ACTION_DIM].T / self.x_std, lin.weight)
            e_n = (graph.edge_attr.to(dev) - self.e_mean) / self.e_std
            e = self.edge_encoder(e_n)  # (E, H_e)
            edge_index = graph.edge_index.to(dev)
            weights = [block.inference_weights() for block in self.blocks] if c.factorised else None
            ze = e @ weights[0].e_t if weights else None
            topologies: dict[int, Topology] = {}
            out = []
            for start in range(0, len(actions), chunk):
                za = z_act[start : start + chunk]
                k = za.shape[0]
                if k not in topologies:
                    shift = n * torch.arange(k, device=dev).repeat_interleave(edge_index.shape[1])
                    topologies[k] = Topology.of(edge_index.repeat(1, k) + shift, k * n, True)
                h = self.node_encoder.tail((z_pos + za[:, None]).view(k * n, -1), inplace=True)
                ek = e if c.factorised else e.repeat(k, 1)
                out.append(self._process(h, ek, topologies[k], ze, weights).view(k, n, d))
            return self.denormalise(torch.cat(out))

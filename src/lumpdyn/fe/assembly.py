"""Assembly: model tables -> sparse K, M, C on the six DOFs of every node.

Pure functions: the model goes in, matrices come out.  Element matrices are
computed in batch (numpy over elements) and scattered once with COO.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from lumpdyn.fe import beam, sections
from lumpdyn.fe.model import Model


@dataclass(frozen=True)
class BeamSet:
    """Global-axis element matrices of one beam table."""

    table: str  #: "Rod" or "Lks"
    rows: np.ndarray  #: row of the (expanded) table of each element
    dofs: np.ndarray  #: (n, 12) global DOF indices
    K: np.ndarray  #: (n, 12, 12)
    M: np.ndarray  #: (n, 12, 12)
    alpha: np.ndarray  #: (n,) Rayleigh mass coefficient c_alpha [1/s]
    beta: np.ndarray  #: (n,) Rayleigh stiffness coefficient c_beta [s]
    length: np.ndarray  #: (n,) [m]
    area: np.ndarray  #: (n,) [m^2]
    rho: np.ndarray  #: (n,) [kg/m^3]
    rigid: np.ndarray = None  #: (n,) bool, rigid links (stiffness not assembled: exact constraints)


@dataclass(frozen=True)
class Assembly:
    """Assembled matrices of a model (before constraints), SI units."""

    K: sp.csr_matrix
    M: sp.csr_matrix
    C: sp.csr_matrix
    beams: tuple  #: BeamSet per beam table


def expand_subdivisions(model: Model) -> Model:
    """Split every beam row with ``N > 1`` into N equal elements with new intermediate nodes.

    New nodes get ids above the largest id of the model, in row order.
    Returns ``model`` itself when nothing needs splitting.
    """
    if not any(t.shape[0] and np.any(t[:, 12] > 1) for t in (model.rod, model.lks)):
        return model
    geo = [model.geo]
    next_id = int(model.node_ids.max()) + 1
    new_tables = {}
    for key in ("rod", "lks"):
        tab = getattr(model, key)
        rows = []
        for row in tab:
            n = int(row[12])
            if n <= 1:
                rows.append(row)
                continue
            x1, x2 = model.coords(row[0]), model.coords(row[1])
            chain = [int(row[0])]
            for k in range(1, n):
                p = x1 + (x2 - x1) * k / n
                geo.append(np.array([[next_id, *p]]))
                chain.append(next_id)
                next_id += 1
            chain.append(int(row[1]))
            for a, b in zip(chain[:-1], chain[1:]):
                r = row.copy()
                r[0], r[1], r[12] = a, b, 1
                rows.append(r)
        new_tables[key] = np.array(rows) if rows else tab
    return model.replace(geo=np.vstack(geo), **new_tables)


def beam_set(model: Model, table: str, lumped: bool = False) -> BeamSet | None:
    """Element matrices in global axes for the ``Rod`` or ``Lks`` table of an expanded model."""
    tab = model.rod if table == "Rod" else model.lks
    if tab.shape[0] == 0:
        return None
    i1, i2 = model.node_indices(tab[:, 0]), model.node_indices(tab[:, 1])
    R, length = beam.local_frames(model.geo[i1, 1:4], model.geo[i2, 1:4], tab[:, 3])
    rho, E, nu = tab[:, 7], tab[:, 8], tab[:, 9]
    props = sections.rod_sections if table == "Rod" else sections.lks_sections
    sec = props(tab[:, 4], tab[:, 5], tab[:, 6], nu)
    G = E / (2.0 * (1.0 + nu))
    Kl, Ml = beam.local_matrices(length, E, G, rho, sec, lumped=lumped)
    dofs = np.hstack([6 * i1[:, None] + np.arange(6), 6 * i2[:, None] + np.arange(6)])
    rigid = model.rigid_rows("rod" if table == "Rod" else "lks")
    Kl[rigid] = 0.0  # a rigid link stores no energy: its kinematics are exact constraints
    return BeamSet(
        table=table,
        rows=np.arange(tab.shape[0]),
        dofs=dofs,
        K=beam.to_global(R, Kl),
        M=beam.to_global(R, Ml),
        alpha=tab[:, 10],
        beta=tab[:, 11],
        length=length,
        area=sec["A"],
        rho=rho,
        rigid=rigid,
    )


def node_mass_blocks(model: Model) -> tuple[np.ndarray, np.ndarray]:
    """(dofs (n, 6), blocks (n, 6, 6)) of the Mss lumped masses."""
    mss = model.mss
    n = mss.shape[0]
    blocks = np.zeros((n, 6, 6))
    if hasattr(model, "node_indices"):
        idx = model.node_indices(mss[:, 0]).astype(np.int64).reshape(n)
    else:  # any object with node_index (fe.parametric passes a stand-in for one Mss row)
        idx = np.array([model.node_index(i) for i in mss[:, 0]], dtype=np.int64).reshape(n)
    for k in range(3):
        blocks[:, k, k] = mss[:, 1]
    jxx, jyy, jzz, jxy, jxz, jyz = (mss[:, c] for c in range(2, 8))
    blocks[:, 3, 3], blocks[:, 4, 4], blocks[:, 5, 5] = jxx, jyy, jzz
    blocks[:, 3, 4] = blocks[:, 4, 3] = -jxy
    blocks[:, 3, 5] = blocks[:, 5, 3] = -jxz
    blocks[:, 4, 5] = blocks[:, 5, 4] = -jyz
    return 6 * idx[:, None] + np.arange(6), blocks


def lumped_pairs(model: Model, table: np.ndarray):
    """Scatter data of Els/Dmp rows: (i, j, v) triplets of the 2x2 (or 1x1 to ground) blocks."""
    if table.shape[0] == 0:
        return np.zeros(0, int), np.zeros(0, int), np.zeros(0)
    d1 = 6 * model.node_indices(table[:, 0]) + table[:, 1].astype(np.int64) - 1
    ground = table[:, 2] == 0
    d2 = np.full(d1.size, -1, dtype=np.int64)
    if np.any(~ground):
        d2[~ground] = 6 * model.node_indices(table[~ground, 2]) + table[~ground, 3].astype(np.int64) - 1
    k = table[:, 4]
    i = [d1, d1[~ground], d2[~ground], d2[~ground]]
    j = [d1, d2[~ground], d1[~ground], d2[~ground]]
    v = [k, -k[~ground], -k[~ground], k[~ground]]
    return np.concatenate(i), np.concatenate(j), np.concatenate(v)


def _scatter(n, parts):
    rows, cols, vals = [], [], []
    for i, j, v in parts:
        rows.append(np.ravel(i))
        cols.append(np.ravel(j))
        vals.append(np.ravel(v))
    if not rows:
        return sp.csr_matrix((n, n))
    return sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)).tocsr()


def _block_parts(dofs, blocks):
    nd = dofs.shape[1]
    i = np.repeat(dofs[:, :, None], nd, axis=2)
    j = np.repeat(dofs[:, None, :], nd, axis=1)
    return i, j, blocks


def assemble(model: Model, lumped: bool = False) -> Assembly:
    """Assemble K, M and C of an (already expanded) model on all its 6n DOFs.

    Parameters
    ----------
    model : Model
        Beams with ``N > 1`` must have been split with :func:`expand_subdivisions`.
    lumped : bool
        Lumped beam mass instead of consistent.

    Returns
    -------
    Assembly
        ``K`` [N/m...], ``M`` [kg...], ``C`` (Dmp plus element Rayleigh damping) [N s/m...].
    """
    n = model.n_dofs
    beams = tuple(b for b in (beam_set(model, "Rod", lumped), beam_set(model, "Lks", lumped)) if b is not None)
    k_parts = [_block_parts(b.dofs, b.K) for b in beams]
    m_parts = [_block_parts(b.dofs, b.M) for b in beams]
    c_parts = [
        _block_parts(b.dofs, b.alpha[:, None, None] * b.M + b.beta[:, None, None] * b.K)
        for b in beams
        if np.any(b.alpha) or np.any(b.beta)
    ]
    if model.mss.shape[0]:
        m_parts.append(_block_parts(*node_mass_blocks(model)))
    if model.els.shape[0]:
        k_parts.append(lumped_pairs(model, model.els))
    if model.dmp.shape[0]:
        c_parts.append(lumped_pairs(model, model.dmp))
    return Assembly(K=_scatter(n, k_parts), M=_scatter(n, m_parts), C=_scatter(n, c_parts), beams=beams)

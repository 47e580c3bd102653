"""The two-FMU systems of MRBDSystem.ssp (half car) and MRBDFullSystem.ssp (full car): their
connections and the algebraic loops of a dependency graph (tests/test_system_files.py,
test_fmi3_model_description.py)."""

import numpy as np

#: (start component, its output, end component, its input) of the half car's system.
CONNECTIONS = {
    ("HalfCarBody", name, "MRBDPack", name)
    for name in ("chassis.z", "chassis.theta", "chassis.v", "chassis.omega")
} | {("MRBDPack", name, "HalfCarBody", name) for name in ("pack.force", "pack.moment")}

CORNERS = ("frontLeft", "frontRight", "rearLeft", "rearRight")

#: The full car's: each pad's chassis attachment point's motion to the pack, each pad's force
#: back to the body.
FULL_CONNECTIONS = {
    ("FullCarBody", f"attachment.{corner}.{quantity}", "MRBDPack4", f"attachment.{corner}.{quantity}")
    for corner in CORNERS
    for quantity in ("z", "v")
} | {("MRBDPack4", f"pack.{corner}.force", "FullCarBody", f"pack.{corner}.force") for corner in CORNERS}


def algebraic_loops(edges):
    """Node sets of the strongly connected parts with more than one node:
    exactly the sets whose edges form an SCC of size > 1 in OMSimulator's
    edge graph (a self-dependency alone is no loop there)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    nodes = sorted({n for e in edges for n in e})
    index = {n: i for i, n in enumerate(nodes)}
    rows, cols = zip(*[(index[a], index[b]) for a, b in edges])
    adjacency = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(len(nodes), len(nodes)))
    _, labels = connected_components(adjacency, directed=True, connection="strong")
    groups = {}
    for node, label in zip(nodes, labels):
        groups.setdefault(label, set()).add(node)
    return [g for g in groups.values() if len(g) > 1]

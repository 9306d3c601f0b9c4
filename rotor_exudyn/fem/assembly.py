"""Assembly of element arrays into the global DOF vector/matrix, and condensation onto free DOFs."""
from __future__ import annotations

import numpy as np

from rotor_exudyn.fem.mesh import BladeMesh


def assemble_vector(mesh: BladeMesh, element_vectors: np.ndarray) -> np.ndarray:
    """Global vector (N,) from element vectors (n, 15)."""
    out = np.zeros(mesh.dof_count)
    np.add.at(out, mesh.element_dofs, element_vectors)
    return out


def assemble_matrix(mesh: BladeMesh, element_matrices: np.ndarray) -> np.ndarray:
    """Global dense matrix (N, N) from element matrices (n, 15, 15), or k of them (k, N, N) from
    (k, n, 15, 15), in one ``bincount`` over the flat global indices (several times faster than
    ``np.add.at``, same summation order); the 20-element blade has N = 186."""
    count, dofs = mesh.dof_count, mesh.element_dofs
    stacked = np.asarray(element_matrices).reshape((-1,) + dofs.shape + (dofs.shape[1],))
    flat = (dofs[:, :, None] * count + dofs[:, None, :]).ravel()
    index = (np.arange(stacked.shape[0])[:, None] * count * count + flat).ravel()
    out = np.bincount(index, weights=stacked.ravel(), minlength=stacked.shape[0] * count * count)
    return out.reshape(np.shape(element_matrices)[:-3] + (count, count))


def condense(matrix: np.ndarray, free: np.ndarray) -> np.ndarray:
    """The free-free block of a global matrix (Dirichlet DOFs removed)."""
    return matrix[np.ix_(free, free)]

"""Harmonic analysis of periodic rotor quantities over one revolution.

Convention (docs/conventions.md): a periodic quantity f(psi) is written

    f(psi) = A_0 + sum_{n >= 1} A_n cos(n psi + phase_n),

with A_n >= 0 in the quantity's unit and phase_n in radians inside the code (degrees only in the
CLI's JSON and CSV). With uniformly spaced samples f_k = f(2 pi k / N), k = 0..N-1, the discrete
Fourier coefficients c_n = (2 / N) sum_k f_k exp(-i n psi_k) give A_n exp(i phase_n) = c_n for
1 <= n < N/2 and A_0 = c_0 / 2 (exact for band-limited f).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np


@dataclass(frozen=True)
class Harmonics:
    """Harmonics 0..n_max of one periodic quantity.

    Fields
    ------
    orders : (n_max+1,) harmonic orders n [per rev]
    amplitude : (n_max+1,) A_n (A_0 is the signed steady value) [unit of the quantity]
    phase_rad : (n_max+1,) phase_n [rad] (0 for n = 0)
    """

    orders: np.ndarray
    amplitude: np.ndarray
    phase_rad: np.ndarray

    @property
    def steady(self) -> float:
        return float(self.amplitude[0])

    @property
    def complex(self) -> np.ndarray:
        """(n_max+1,) the complex coefficients A_n exp(i phase_n) (A_0 real)."""
        return self.amplitude * np.exp(1j * self.phase_rad)

    def evaluate(self, psi_rad) -> np.ndarray:
        """The truncated series at azimuths ``psi_rad``."""
        psi = np.asarray(psi_rad, dtype=float)
        n = self.orders[1:, None]
        oscillatory = (self.amplitude[1:, None] * np.cos(n * psi.ravel()[None, :] + self.phase_rad[1:, None])).sum(axis=0)
        return (self.amplitude[0] + oscillatory).reshape(psi.shape)

    def as_rows_deg(self) -> list[list[float]]:
        """``[[n, amplitude, phase_deg], ...]`` for JSON output."""
        return [[int(n), float(a), float(np.degrees(p))] for n, a, p in zip(self.orders, self.amplitude, self.phase_rad)]


def harmonics(samples, n_max: int) -> Harmonics:
    """Harmonics 0..n_max of one revolution of uniformly spaced samples, psi_k = 2 pi k / N.

    The samples must cover exactly one revolution without repeating the end point. n_max must
    be below N/2 (Nyquist); a clear error is raised otherwise.
    """
    f = np.asarray(samples, dtype=float)
    if f.ndim != 1:
        raise ValueError(f"samples must be one-dimensional, got shape {f.shape}")
    count = f.size
    if n_max < 0 or 2 * n_max >= count:
        raise ValueError(f"n_max = {n_max} needs more than {2 * n_max} samples per revolution, got {count}")
    if not np.all(np.isfinite(f)):
        raise ValueError("samples contain NaN or inf")
    c = np.fft.rfft(f)[: n_max + 1] * (2.0 / count)
    amplitude = np.abs(c)
    phase = np.angle(c)
    amplitude[0] = c[0].real / 2.0
    phase[0] = 0.0
    return Harmonics(np.arange(n_max + 1), amplitude, phase)


def remove_steady(samples) -> np.ndarray:
    """The waveform with its mean (the 0/rev harmonic) removed, as in the paper's figures."""
    f = np.asarray(samples, dtype=float)
    return f - f.mean()


def periodic_shift(samples, fraction: float) -> np.ndarray:
    """f(psi + 2 pi fraction) from one revolution of uniform samples f(2 pi j / n), j = 0..n-1.

    An exact sample shift when ``fraction * n`` is whole, otherwise the band-limited (Fourier)
    shift of the samples.
    """
    values = np.asarray(samples, dtype=float)
    n = values.size
    steps = fraction * n
    if abs(steps - round(steps)) < 1e-12:
        return np.roll(values, -int(round(steps)))
    spectrum = np.fft.rfft(values)
    return np.fft.irfft(spectrum * np.exp(2j * np.pi * fraction * np.arange(spectrum.size)), n)


def fourier_differentiation_matrix(n_points: int) -> np.ndarray:
    """Spectral d/dpsi on n (odd) equispaced points of one period (Trefethen, Spectral Methods in MATLAB, ch. 3)."""
    if n_points % 2 == 0 or n_points < 3:
        raise ValueError(f"n_points must be odd and >= 3, got {n_points}")
    offset = np.arange(n_points)[:, None] - np.arange(n_points)[None, :]
    with np.errstate(divide="ignore"):
        matrix = 0.5 * (-1.0) ** offset / np.sin(offset * np.pi / n_points)
    matrix[offset == 0] = 0.0
    return matrix


def periodic_interpolant(psi_deg, values) -> Callable[[np.ndarray], np.ndarray]:
    """Band-limited (Fourier) interpolant of uniformly sampled one-revolution data, psi from 0.

    The airloads' integrated root moment reaches the 7-DOF swashplate model through this.
    """
    samples = np.asarray(values, dtype=float)
    n = samples.size
    spectrum = np.fft.rfft(samples) / n
    orders = np.arange(spectrum.size)
    weight = np.where((orders == 0) | ((n % 2 == 0) & (orders == n // 2)), 1.0, 2.0)
    start = np.radians(float(np.asarray(psi_deg, dtype=float)[0]))

    def evaluate(psi_rad):
        phase = np.multiply.outer(np.asarray(psi_rad, dtype=float) - start, orders)
        return (np.exp(1j * phase) * (weight * spectrum)).real.sum(axis=-1)

    return evaluate

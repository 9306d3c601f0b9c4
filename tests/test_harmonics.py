import numpy as np
import pytest

from rotor_exudyn.analysis.harmonics import harmonics, periodic_shift, remove_steady


def test_known_series_is_recovered_exactly():
    psi = np.linspace(0, 2 * np.pi, 360, endpoint=False)
    f = 3.0 + 2.0 * np.cos(psi + 0.3) + 0.5 * np.cos(4 * psi - 1.2) - 0.25 * np.sin(7 * psi)
    h = harmonics(f, 10)
    assert h.steady == pytest.approx(3.0, abs=1e-12)
    assert h.amplitude[1] == pytest.approx(2.0, abs=1e-12) and h.phase_rad[1] == pytest.approx(0.3, abs=1e-12)
    assert h.amplitude[4] == pytest.approx(0.5, abs=1e-12) and h.phase_rad[4] == pytest.approx(-1.2, abs=1e-12)
    # -0.25 sin(7 psi) = 0.25 cos(7 psi + pi/2)
    assert h.amplitude[7] == pytest.approx(0.25, abs=1e-12) and h.phase_rad[7] == pytest.approx(np.pi / 2, abs=1e-12)
    assert np.allclose(h.evaluate(psi), f, atol=1e-12)
    assert h.as_rows_deg()[4][2] == pytest.approx(np.degrees(-1.2))


def test_negative_steady_and_nyquist_guard():
    assert harmonics(np.full(8, -2.0), 3).steady == pytest.approx(-2.0)
    with pytest.raises(ValueError, match="needs more than"):
        harmonics(np.zeros(20), 10)
    with pytest.raises(ValueError, match="NaN"):
        harmonics(np.array([0.0, np.nan, 1.0, 2.0]), 1)


def test_remove_steady():
    assert np.allclose(remove_steady([1.0, 2.0, 3.0]), [-1.0, 0.0, 1.0])


@pytest.mark.parametrize("samples, fraction", [(360, 0.25), (90, 0.25), (91, 0.25), (91, 0.1234)])
def test_periodic_shift_is_the_band_limited_series_at_the_shifted_azimuth(samples, fraction):
    """f(psi + 2 pi fraction) of a series below Nyquist, against the series itself: exact sample
    shifts (360 and 90 samples, a quarter turn) and Fourier shifts (91 samples) to round-off."""
    psi = 2.0 * np.pi * np.arange(samples) / samples

    def series(angle):
        return 3.0 + 2.0 * np.cos(angle + 0.4) - 1.5 * np.sin(3.0 * angle - 1.1) + 0.5 * np.cos(7.0 * angle)

    shifted = periodic_shift(series(psi), fraction)
    np.testing.assert_allclose(shifted, series(psi + 2.0 * np.pi * fraction), rtol=0.0, atol=1e-13)

"""Irregular seas: wave spectra and short-term response statistics.

This module implements ``theory.md`` section 5 (and parts 4 and 7 of issue 4):
one-sided wave-elevation spectra, spectral moments of a linear response
``S_R(w) = |H(w)|^2 S_eta(w)``, significant amplitudes, mean zero-crossing
periods, bandwidth and most probable maxima, with an analytic treatment of
sharp (near-trapped) resonances given as complex poles.

Conventions
-----------
* ``omega`` is the circular wave frequency in rad/s; spectra are one-sided,
  ``S_eta(omega)`` in m^2 s/rad, so that ``m0 = int_0^inf S_eta dw`` is the
  variance of the elevation in m^2.
* Spectral moments ``m_n = int_0^inf w^n S(w) dw``.
* Significant wave height ``Hs = 4 sqrt(m0)`` (exactly, by construction of every
  spectrum here). The significant *amplitude* of a response is ``2 sqrt(m0)``
  (theory.md section 5); the significant *double amplitude* (crest to trough,
  "significant height" of the response) is ``4 sqrt(m0)``.
* Transfer functions are per unit wave amplitude (A = 1 m), complex with the
  project's time dependence ``x(t) = Re[X exp(-i w t)]``. A damped (causal)
  resonance is then a pole in the lower half plane, ``w_p = w_r - i w_r/(2Q)``.

Spectra
-------
:class:`PiersonMoskowitz`
    Pierson & Moskowitz (1964), one parameter (the spectrum used by
    Curphey & Lee, 1977).
:class:`Bretschneider`
    Bretschneider / ITTC two-parameter spectrum (ITTC 1978), built from
    ``(hs, tp)``, or with :meth:`Bretschneider.from_tz` /
    :meth:`Bretschneider.from_t1`.
:class:`Jonswap`
    Hasselmann et al. (1973), peak enhancement normalized numerically so that
    ``4 sqrt(m0) = Hs`` exactly.

References
----------
.. [PM64] Pierson, W. J. and Moskowitz, L. (1964). A proposed spectral form for
   fully developed wind seas based on the similarity theory of
   S. A. Kitaigorodskii. J. Geophys. Res. 69(24), 5181-5190.
.. [ITTC78] ITTC (1978). Report of the Seakeeping Committee, 15th ITTC, The
   Hague; ITTC Recommended Procedures 7.5-02-07-02.1, "Seakeeping experiments"
   (two-parameter spectrum in terms of Hs and T1).
.. [H73] Hasselmann, K. et al. (1973). Measurements of wind-wave growth and swell
   decay during the Joint North Sea Wave Project (JONSWAP). Dtsch. Hydrogr. Z.,
   Erg.-H. A(8), No. 12.
.. [LH52] Longuet-Higgins, M. S. (1952). On the statistical distribution of the
   heights of sea waves. J. Mar. Res. 11, 245-266.
.. [CLH56] Cartwright, D. E. and Longuet-Higgins, M. S. (1956). The statistical
   distribution of the maxima of a random function. Proc. R. Soc. A 237, 212-232.
.. [O73] Ochi, M. K. (1973). On prediction of extreme values. J. Ship Res.
   17(1), 29-37; Ochi, M. K. (1998). Ocean Waves, Cambridge Univ. Press, ch. 3.
"""

from __future__ import annotations

import abc
import dataclasses
import logging
import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import integrate, interpolate, special

LOG = logging.getLogger(__name__)

__all__ = [
    "G_DEFAULT",
    "PM_ALPHA",
    "PM_BETA",
    "SpectralGridWarning",
    "WaveSpectrum",
    "PiersonMoskowitz",
    "Bretschneider",
    "Jonswap",
    "Resonance",
    "PoleTerm",
    "ResponseStatistics",
    "HsSweep",
    "response_moments",
    "response_statistics",
    "significant_amplitude_vs_hs",
]

#: Gravity default, m/s^2 (theory.md section 1).
G_DEFAULT = 9.81
#: Phillips constant of the Pierson-Moskowitz spectrum [PM64].
PM_ALPHA = 8.1e-3
#: Shape constant beta of the Pierson-Moskowitz spectrum, with w0 = g / U19.5 [PM64].
PM_BETA = 0.74

# Tolerances, in one place.
#: Fraction of the wave energy allowed outside the frequency grid before warning.
ENERGY_OUTSIDE_TOLERANCE = 5e-3
#: Gauss-Legendre nodes per quadrature sub-interval.
GAUSS_ORDER = 8
#: Largest quadrature sub-interval, as a fraction of max(peak frequency, w).
SUBINTERVAL_FRACTION = 0.025
#: Relative tolerance of the adaptive quadratures used for numerical moments.
QUAD_EPSREL = 1e-12

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(GAUSS_ORDER)


_INTERPOLATIONS = ("cubic", "pchip", "linear")


class SpectralGridWarning(UserWarning):
    """The frequency grid misses a significant part of the wave energy."""


def _check_positive(owner: str, name: str, value: Any) -> float:
    """Return ``value`` as float, or raise ValueError naming it when not > 0 and finite."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{owner}: {name} must be a positive finite number, got {value!r}") from None
    if not (math.isfinite(x) and x > 0.0):
        raise ValueError(f"{owner}: {name} must be positive and finite, got {name}={value!r}")
    return x


# ---------------------------------------------------------------------------
# Wave spectra
# ---------------------------------------------------------------------------


class WaveSpectrum(abc.ABC):
    """One-sided wave-elevation spectrum ``S_eta(omega)``.

    Concrete spectra are frozen dataclasses exposing the attributes ``hs``
    (significant wave height, m) and ``tp`` (peak period, s), and the methods
    below. Moments ``m_n`` with ``n >= 4`` diverge for the ``omega^-5`` tail of
    every spectrum here and are returned as ``inf``.
    """

    hs: float
    tp: float

    @abc.abstractmethod
    def __call__(self, omega: Any) -> np.ndarray:
        """Spectral density.

        Parameters
        ----------
        omega : (n,) float, rad/s
            Circular frequencies (any shape is accepted; ``omega <= 0`` gives 0).

        Returns
        -------
        (n,) float, m^2 s/rad
            ``S_eta(omega)``, same shape as ``omega``.
        """

    @abc.abstractmethod
    def moment(self, n: float) -> float:
        """Spectral moment ``m_n = int_0^inf w^n S(w) dw``, m^2 (rad/s)^n."""

    @property
    def peak_frequency(self) -> float:
        """Peak circular frequency ``w_p = 2 pi / tp``, rad/s."""
        return 2.0 * math.pi / self.tp

    @property
    def tz(self) -> float:
        """Mean zero up-crossing period ``2 pi sqrt(m0 / m2)``, s."""
        return 2.0 * math.pi * math.sqrt(self.moment(0) / self.moment(2))

    @property
    def t1(self) -> float:
        """Mean (centroid) period ``T1 = 2 pi m0 / m1``, s."""
        return 2.0 * math.pi * self.moment(0) / self.moment(1)

    def partial_moment(self, n: float, omega_min: float, omega_max: float) -> float:
        """Moment over a frequency band, ``int_{w_min}^{w_max} w^n S(w) dw``.

        Parameters
        ----------
        n : float
            Order of the moment.
        omega_min, omega_max : float, rad/s
            Band limits, ``0 <= omega_min <= omega_max`` (``omega_max`` may be inf).

        Returns
        -------
        float, m^2 (rad/s)^n
        """
        lo, hi = float(omega_min), float(omega_max)
        if not (0.0 <= lo <= hi):
            raise ValueError(f"partial_moment: need 0 <= omega_min <= omega_max, got {lo!r}, {hi!r}")
        if lo == hi:
            return 0.0

        def f(w: float) -> float:
            return float(self(np.array([w]))[0]) * w**n

        wp = self.peak_frequency
        pieces = [lo] + [x for x in (0.5 * wp, wp, 2.0 * wp) if lo < x < hi] + [hi]
        total = 0.0
        for a, b in zip(pieces[:-1], pieces[1:]):
            val, _ = integrate.quad(f, a, b, epsabs=0.0, epsrel=QUAD_EPSREL, limit=200)
            total += val
        return total

    def energy_fraction_outside(self, omega_min: float, omega_max: float) -> float:
        """Fraction of ``m0`` lying outside ``[omega_min, omega_max]`` (rad/s)."""
        inside = self.partial_moment(0, omega_min, omega_max)
        return max(0.0, 1.0 - inside / self.moment(0))


def _bretschneider_partial(a: float, b: float, n: float, lo: float, hi: float) -> float:
    """``int_lo^hi w^n a w^-5 exp(-b w^-4) dw``, closed form.

    With ``x = b w^-4`` the integral is ``(a/4) b^{(n-4)/4} int x^{-n/4} e^{-x} dx``,
    an incomplete gamma function of order ``s = 1 - n/4`` (``n < 4``); ``n = 4``
    gives the exponential integral ``E1``.
    """
    x_lo = math.inf if lo <= 0.0 else b / lo**4
    x_hi = 0.0 if math.isinf(hi) else b / hi**4
    if n < 4:
        s = 1.0 - n / 4.0
        # Q(s, x_hi) - Q(s, x_lo): accurate for small bands in either tail.
        frac = special.gammaincc(s, x_hi) - special.gammaincc(s, x_lo)
        return 0.25 * a * b ** (-s) * special.gamma(s) * float(frac)
    if n == 4:
        if x_hi == 0.0:
            return math.inf
        e_lo = 0.0 if math.isinf(x_lo) else float(special.exp1(x_lo))
        return 0.25 * a * (float(special.exp1(x_hi)) - e_lo)
    if math.isinf(hi):
        return math.inf
    val, _ = integrate.quad(
        lambda w: a * w ** (n - 5.0) * math.exp(-b / w**4) if w > 0 else 0.0,
        lo, hi, epsabs=0.0, epsrel=QUAD_EPSREL, limit=200,
    )
    return val


class _BretschneiderForm(WaveSpectrum):
    """Shared closed forms of ``S = a w^-5 exp(-b w^-4)``.

    Moments (``n < 4``): ``m_n = (a/4) b^{(n-4)/4} Gamma(1 - n/4)``; hence
    ``m0 = a / (4 b)``, peak ``w_p^4 = 4 b / 5``,
    ``Tz = 2 pi / (pi b)^{1/4}`` and ``T1 = 2 pi / (Gamma(3/4) b^{1/4})``.
    """

    @property
    @abc.abstractmethod
    def _ab(self) -> tuple[float, float]:
        """Coefficients ``(a, b)`` in SI units."""

    def __call__(self, omega: Any) -> np.ndarray:
        a, b = self._ab
        w = np.asarray(omega, dtype=float)
        pos = w > 0.0
        ws = np.where(pos, w, 1.0)
        # exp underflows to 0 cleanly; no overflow is possible since b / w^4 >= 0.
        return np.where(pos, a * ws**-5 * np.exp(-b / ws**4), 0.0)

    def moment(self, n: float) -> float:
        a, b = self._ab
        if n >= 4:
            return math.inf
        s = 1.0 - n / 4.0
        return 0.25 * a * b ** (-s) * special.gamma(s)

    def partial_moment(self, n: float, omega_min: float, omega_max: float) -> float:
        lo, hi = float(omega_min), float(omega_max)
        if not (0.0 <= lo <= hi):
            raise ValueError(f"partial_moment: need 0 <= omega_min <= omega_max, got {lo!r}, {hi!r}")
        a, b = self._ab
        return _bretschneider_partial(a, b, n, lo, hi)

    @property
    def peak_frequency(self) -> float:
        return (0.8 * self._ab[1]) ** 0.25

    @property
    def tz(self) -> float:
        return 2.0 * math.pi / (math.pi * self._ab[1]) ** 0.25

    @property
    def t1(self) -> float:
        return 2.0 * math.pi / (special.gamma(0.75) * self._ab[1] ** 0.25)


@dataclass(frozen=True)
class PiersonMoskowitz(_BretschneiderForm):
    r"""Pierson-Moskowitz spectrum of a fully developed sea [PM64].

    ``S(w) = alpha g^2 w^-5 exp(-beta (w0 / w)^4)``, ``w0 = g / U19.5``,
    ``alpha = 8.1e-3`` (Phillips constant), ``beta = 0.74``, U19.5 the wind speed
    19.5 m above the sea surface.

    Parametrization by Hs. The moments of ``a w^-5 exp(-b w^-4)`` are
    ``m_n = (a/4) b^{(n-4)/4} Gamma(1 - n/4)`` (substitute ``x = b w^-4``), so
    ``m0 = alpha g^2 / (4 beta w0^4)``. Imposing ``Hs = 4 sqrt(m0)`` exactly gives
    ``beta w0^4 = 4 alpha g^2 / Hs^2``, i.e.

    ``S(w) = alpha g^2 w^-5 exp(-4 alpha g^2 / (Hs^2 w^4))``

    (``4 alpha g^2 = 3.118`` with g = 9.81, the familiar ``3.11 / Hs^2``) and
    ``Hs = 2 sqrt(alpha / beta) U19.5^2 / g = 0.2093 U19.5^2 / g``.
    Derived periods: ``w_p = (16 alpha g^2 / (5 Hs^2))^{1/4}``,
    ``Tz = Tp (0.8 / pi)^{1/4} = 0.7104 Tp``, ``T1 = Tp 0.8^{1/4} / Gamma(3/4) = 0.7718 Tp``.

    Parameters
    ----------
    hs : float, m
        Significant wave height, ``4 sqrt(m0)``.
    g : float, m/s^2
        Gravity (keyword-only).
    """

    hs: float
    _: dataclasses.KW_ONLY
    g: float = G_DEFAULT

    def __post_init__(self) -> None:
        object.__setattr__(self, "hs", _check_positive("PiersonMoskowitz", "hs", self.hs))
        object.__setattr__(self, "g", _check_positive("PiersonMoskowitz", "g", self.g))

    @classmethod
    def from_wind_speed(cls, u19_5: float, *, g: float = G_DEFAULT) -> PiersonMoskowitz:
        """Spectrum for the wind speed ``u19_5`` (m/s, at 19.5 m): ``Hs = 2 sqrt(alpha/beta) U^2 / g``."""
        u = _check_positive("PiersonMoskowitz.from_wind_speed", "u19_5", u19_5)
        g = _check_positive("PiersonMoskowitz.from_wind_speed", "g", g)
        return cls(2.0 * math.sqrt(PM_ALPHA / PM_BETA) * u * u / g, g=g)

    @property
    def wind_speed(self) -> float:
        """Wind speed U19.5 (m/s) of the fully developed sea with this Hs."""
        return math.sqrt(self.hs * self.g / (2.0 * math.sqrt(PM_ALPHA / PM_BETA)))

    @property
    def _ab(self) -> tuple[float, float]:
        a = PM_ALPHA * self.g**2
        return a, 4.0 * a / self.hs**2

    @property
    def tp(self) -> float:  # type: ignore[override]
        """Peak period, s (derived from hs)."""
        return 2.0 * math.pi / self.peak_frequency


@dataclass(frozen=True)
class Bretschneider(_BretschneiderForm):
    r"""Bretschneider / ITTC two-parameter spectrum [ITTC78].

    ``S(w) = (5/16) Hs^2 w_p^4 w^-5 exp(-(5/4) (w_p / w)^4)``, ``w_p = 2 pi / Tp``,
    which has ``4 sqrt(m0) = Hs`` exactly and its maximum at ``w_p``.

    Equivalent forms (exact constants, from the moments of
    ``a w^-5 exp(-b w^-4)``, see :class:`PiersonMoskowitz`):

    * mean period ``T1 = 2 pi m0/m1``: ``b = (2 pi / Gamma(3/4))^4 / T1^4 = 691.17 / T1^4``,
      ``a = b Hs^2 / 4 = 172.79 Hs^2 / T1^4``: the ITTC form
      ``173 Hs^2 T1^-4 w^-5 exp(-691 T1^-4 w^-4)`` (the ITTC constants are these,
      rounded; here the exact values are used);
    * zero-crossing period ``Tz``: ``b = 16 pi^3 / Tz^4 = 496.1 / Tz^4``,
      ``a = 4 pi^3 Hs^2 / Tz^4 = 124.0 Hs^2 / Tz^4``;
    * ``Tz = (0.8/pi)^{1/4} Tp = 0.7104 Tp``, ``T1 = 0.8^{1/4} Tp / Gamma(3/4) = 0.7718 Tp``.

    With ``Tp`` equal to the Pierson-Moskowitz peak period for the same Hs this
    is the Pierson-Moskowitz spectrum.

    Parameters
    ----------
    hs : float, m
        Significant wave height.
    tp : float, s
        Peak period. Use :meth:`from_tz` or :meth:`from_t1` for the other periods.
    """

    hs: float
    tp: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "hs", _check_positive("Bretschneider", "hs", self.hs))
        object.__setattr__(self, "tp", _check_positive("Bretschneider", "tp", self.tp))

    @classmethod
    def from_tz(cls, hs: float, tz: float) -> Bretschneider:
        """Spectrum from Hs (m) and the mean zero-crossing period Tz (s): ``Tp = Tz (pi/0.8)^{1/4}``."""
        tz = _check_positive("Bretschneider.from_tz", "tz", tz)
        return cls(hs, tz * (math.pi / 0.8) ** 0.25)

    @classmethod
    def from_t1(cls, hs: float, t1: float) -> Bretschneider:
        """Spectrum from Hs (m) and the mean period T1 (s) (ITTC): ``Tp = T1 Gamma(3/4) / 0.8^{1/4}``."""
        t1 = _check_positive("Bretschneider.from_t1", "t1", t1)
        return cls(hs, t1 * special.gamma(0.75) / 0.8**0.25)

    @property
    def _ab(self) -> tuple[float, float]:
        b = 1.25 * (2.0 * math.pi / self.tp) ** 4
        return 0.25 * b * self.hs**2, b

    @property
    def peak_frequency(self) -> float:
        return 2.0 * math.pi / self.tp


@dataclass(frozen=True)
class Jonswap(WaveSpectrum):
    r"""JONSWAP spectrum [H73], normalized to ``4 sqrt(m0) = Hs`` exactly.

    ``S(w) = C (5/16) Hs^2 w_p^4 w^-5 exp(-(5/4)(w_p/w)^4) gamma^r``,
    ``r = exp(-(w - w_p)^2 / (2 sigma^2 w_p^2))``, ``sigma = sigma_a`` for
    ``w <= w_p`` and ``sigma_b`` above. Instead of the fitted factor
    ``C ~ 1 - 0.287 ln(gamma)`` the normalization is computed: with
    ``x = w / w_p`` and ``s(x) = x^-5 exp(-5/4 x^-4) gamma^r(x)``,
    ``S(w) = (Hs^2 / 16) s(w/w_p) / (w_p I_0)``, ``I_n = int_0^inf x^n s(x) dx``,
    evaluated by adaptive quadrature on ``[0, 1 + 40 sigma_b]`` (relative tolerance
    1e-12) plus the closed-form Bretschneider tail beyond, where
    ``gamma^r - 1 < 1e-300``. Moments are ``m_n = (Hs^2/16) w_p^n I_n / I_0``.
    The maximum is at ``w_p`` for every gamma (both factors are stationary there),
    and ``gamma = 1`` gives :class:`Bretschneider` ``(hs, tp)``.

    Parameters
    ----------
    hs : float, m
        Significant wave height.
    tp : float, s
        Peak period.
    gamma : float
        Peak enhancement factor, ``>= 1`` (3.3 is the JONSWAP mean).
    sigma_a, sigma_b : float
        Peak widths below and above ``w_p`` (0.07 and 0.09 [H73]).
    """

    hs: float
    tp: float
    gamma: float = 3.3
    _: dataclasses.KW_ONLY
    sigma_a: float = 0.07
    sigma_b: float = 0.09
    _norm: float = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name in ("hs", "tp", "gamma", "sigma_a", "sigma_b"):
            object.__setattr__(self, name, _check_positive("Jonswap", name, getattr(self, name)))
        if self.gamma < 1.0:
            raise ValueError(f"Jonswap: gamma must be >= 1, got gamma={self.gamma!r}")
        object.__setattr__(self, "_norm", self._shape_moment(0))

    def _shape(self, x: np.ndarray) -> np.ndarray:
        """Unnormalized shape ``s(x)``, ``x = w / w_p`` (x > 0)."""
        sig = np.where(x <= 1.0, self.sigma_a, self.sigma_b)
        r = np.exp(-((x - 1.0) ** 2) / (2.0 * sig**2))
        return x**-5 * np.exp(-1.25 / x**4) * self.gamma**r

    def _shape_moment(self, n: float) -> float:
        """``I_n = int_0^inf x^n s(x) dx`` (n < 4)."""
        x_t = 1.0 + 40.0 * self.sigma_b

        def f(x: float) -> float:
            return float(self._shape(np.array([x]))[0]) * x**n if x > 0.0 else 0.0

        total = 0.0
        for a, b in ((0.0, 0.5), (0.5, 1.0), (1.0, min(2.0, x_t)), (min(2.0, x_t), x_t)):
            if b > a:
                total += integrate.quad(f, a, b, epsabs=0.0, epsrel=QUAD_EPSREL, limit=200)[0]
        return total + _bretschneider_partial(1.0, 1.25, n, x_t, math.inf)

    def __call__(self, omega: Any) -> np.ndarray:
        w = np.asarray(omega, dtype=float)
        wp = self.peak_frequency
        pos = w > 0.0
        x = np.where(pos, w, wp) / wp
        return np.where(pos, (self.hs**2 / 16.0) * self._shape(x) / (wp * self._norm), 0.0)

    def moment(self, n: float) -> float:
        if n >= 4:
            return math.inf
        return (self.hs**2 / 16.0) * self.peak_frequency**n * self._shape_moment(n) / self._norm


# ---------------------------------------------------------------------------
# Resonances
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Resonance:
    """A sharp resonance as reported by a resonance finder.

    Parameters
    ----------
    omega : float, rad/s
        Resonant (real) frequency ``w_r``.
    q_factor : float
        Quality factor ``Q = w_r / (2 |Im w_p|)`` (``w_r / Q`` is the half-power
        full width of ``|H|^2``).
    """

    omega: float
    q_factor: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "omega", _check_positive("Resonance", "omega", self.omega))
        object.__setattr__(self, "q_factor", _check_positive("Resonance", "q_factor", self.q_factor))

    @property
    def omega_p(self) -> complex:
        """Complex pole ``w_r - i w_r / (2 Q)``, rad/s (lower half plane: damped for exp(-i w t))."""
        return complex(self.omega, -self.omega / (2.0 * self.q_factor))


@dataclass(frozen=True)
class PoleTerm:
    """Pole part ``R / (w - w_p)`` of a transfer function.

    Parameters
    ----------
    omega_p : complex, rad/s
        Pole, ``Re > 0`` and ``Im < 0`` (damped, with the exp(-i w t) convention).
    residue : complex, [H] rad/s
        Residue ``R`` (units of the transfer function times rad/s).
    """

    omega_p: complex
    residue: complex

    def __post_init__(self) -> None:
        wp = complex(self.omega_p)
        r = complex(self.residue)
        if not (math.isfinite(wp.real) and math.isfinite(wp.imag) and wp.real > 0.0 and wp.imag < 0.0):
            raise ValueError(
                f"PoleTerm: omega_p must be finite with Re > 0 and Im < 0 (damped), got omega_p={self.omega_p!r}"
            )
        if not (math.isfinite(r.real) and math.isfinite(r.imag)):
            raise ValueError(f"PoleTerm: residue must be finite, got residue={self.residue!r}")
        object.__setattr__(self, "omega_p", wp)
        object.__setattr__(self, "residue", r)

    @classmethod
    def from_resonance(cls, resonance: Any, *, residue: complex | None = None,
                       peak: complex | None = None) -> PoleTerm:
        """Pole term from any object with ``omega`` (or ``omega_r``) and ``q_factor``.

        Give exactly one of ``residue`` (``R``) or ``peak``, the complex value of
        the pole part at ``w_r`` (``peak = R / (i Gamma)``, ``Gamma = w_r / (2Q)``;
        not the total H, which includes the background).
        """
        omega = getattr(resonance, "omega", None)
        if omega is None:
            omega = getattr(resonance, "omega_r", None)
        res = Resonance(omega, getattr(resonance, "q_factor", None))
        if (residue is None) == (peak is None):
            raise ValueError("PoleTerm.from_resonance: give exactly one of residue= or peak=")
        if residue is None:
            residue = 1j * (-res.omega_p.imag) * complex(peak)
        return cls(res.omega_p, residue)

    @property
    def omega_r(self) -> float:
        """Resonant frequency ``Re w_p``, rad/s."""
        return self.omega_p.real

    @property
    def half_width(self) -> float:
        """``Gamma = -Im w_p``, rad/s (half width at half power of ``|H|^2``)."""
        return -self.omega_p.imag

    @property
    def q_factor(self) -> float:
        """``Q = w_r / (2 Gamma)``."""
        return self.omega_r / (2.0 * self.half_width)

    def __call__(self, omega: Any) -> np.ndarray:
        """Pole part ``R / (w - w_p)``; (n,) complex for (n,) float ``omega`` (rad/s)."""
        return self.residue / (np.asarray(omega, dtype=float) - self.omega_p)


def _as_pole(obj: Any) -> PoleTerm:
    if isinstance(obj, PoleTerm):
        return obj
    if hasattr(obj, "omega_p") and hasattr(obj, "residue"):
        return PoleTerm(obj.omega_p, obj.residue)
    raise TypeError(
        f"resonances: expected PoleTerm (or an object with omega_p and residue), got {type(obj).__name__}; "
        "build one with PoleTerm.from_resonance(resonance, residue=...)"
    )


# ---------------------------------------------------------------------------
# Quadrature
# ---------------------------------------------------------------------------


def _nodes(breaks: np.ndarray, peak_frequency: float) -> tuple[np.ndarray, np.ndarray]:
    """Composite Gauss-Legendre nodes and weights on ``[breaks[0], breaks[-1]]``.

    Each interval between breaks is split so that no sub-interval is wider than
    ``SUBINTERVAL_FRACTION * max(w_peak, w_left)``: the spectrum is then resolved
    whatever the transfer-function grid.
    """
    left, width = breaks[:-1], np.diff(breaks)
    h_max = SUBINTERVAL_FRACTION * np.maximum(peak_frequency, left)
    nsub = np.maximum(1, np.ceil(width / h_max).astype(int))
    idx = np.repeat(np.arange(width.size), nsub)
    k = np.arange(idx.size) - np.repeat(np.cumsum(nsub) - nsub, nsub)
    h = width[idx] / nsub[idx]
    mid = left[idx] + (k + 0.5) * h
    x = mid[:, None] + 0.5 * h[:, None] * _GAUSS_X
    w = 0.5 * h[:, None] * _GAUSS_W
    return x.ravel(), w.ravel()


class _Interp:
    """Interpolant of (complex) samples.

    'cubic' (not-a-knot spline) is the most accurate for resolved peaks; 'pchip'
    never overshoots (|H|^2 stays between neighbouring samples); 'linear' is the
    most robust.
    """

    def __init__(self, omega: np.ndarray, values: np.ndarray, kind: str) -> None:
        self._complex = np.iscomplexobj(values)
        parts = [values.real, values.imag] if self._complex else [np.asarray(values, dtype=float)]
        if kind == "cubic" and omega.size >= 4:
            self._f = [interpolate.CubicSpline(omega, p, bc_type="not-a-knot", extrapolate=True) for p in parts]
        elif kind in ("pchip", "cubic"):
            self._f = [interpolate.PchipInterpolator(omega, p, extrapolate=True) for p in parts]
        else:
            self._f = [
                (lambda x, p=p: np.interp(x, omega, p)) for p in parts
            ]

    def __call__(self, x: np.ndarray) -> np.ndarray:
        if self._complex:
            return self._f[0](x) + 1j * self._f[1](x)
        return self._f[0](x)


def _cauchy_integral(g: Callable[[np.ndarray], np.ndarray], g_nodes: np.ndarray, x: np.ndarray,
                     w: np.ndarray, z: complex, a: float, b: float) -> complex:
    """``int_a^b g(w) / (w - z) dw`` for smooth g and non-real z, to O(|Im z|^2 g'') .

    With ``c = clip(Re z, a, b)``:
    ``g(c) L0 + g'(c) [(b - a) + (z - c) L0] + int (g - g(c) - g'(c)(w - c)) / (w - z) dw``,
    ``L0 = log(b - z) - log(a - z)`` (principal logs; the path never crosses the cut
    because ``Im(w - z)`` has one sign). The first two terms are exact for any
    ``g(c)``, ``g'(c)``; the remainder is smooth except for a dip of width
    ``|Im z|`` that the quadrature does not resolve, which costs O(g'' Im(z)^2).
    """
    c = min(max(z.real, a), b)
    eps = 1e-6 * max(abs(c), b - a)
    if c - eps < a:
        pts = np.array([c, c + eps])
    elif c + eps > b:
        pts = np.array([c - eps, c])
    else:
        pts = np.array([c - eps, c + eps])
    gp = g(pts)
    slope = (gp[1] - gp[0]) / (pts[1] - pts[0])
    g_c = g(np.array([c]))[0]
    l0 = np.log(complex(b) - z) - np.log(complex(a) - z)
    l1 = (b - a) + (z - c) * l0
    rem = np.sum(w * (g_nodes - g_c - slope * (x - c)) / (x - z))
    return complex(g_c * l0 + slope * l1 + rem)


def _validate_grid(omega: Any, H: Any) -> tuple[np.ndarray, np.ndarray]:
    om = np.asarray(omega, dtype=float)
    h = np.asarray(H)
    if om.ndim != 1 or om.size < 2:
        raise ValueError(f"omega must be a 1-D array of at least 2 frequencies, got shape {om.shape}")
    if h.shape != om.shape:
        raise ValueError(f"H has shape {h.shape} but omega has shape {om.shape}; they must match")
    if not np.all(np.isfinite(om)) or om[0] < 0.0 or np.any(np.diff(om) <= 0.0):
        raise ValueError("omega must be finite, >= 0 and strictly increasing (rad/s)")
    if not np.all(np.isfinite(h)):
        bad = int(np.flatnonzero(~np.isfinite(h))[0])
        raise ValueError(f"H must be finite; H[{bad}]={h[bad].item()!r} at omega={om[bad].item()!r}")
    if not (np.iscomplexobj(h) or np.issubdtype(h.dtype, np.number)):
        raise ValueError(f"H must be numeric, got dtype {h.dtype}")
    return om, (h if np.iscomplexobj(h) else h.astype(float))


def _moments_and_parts(omega: Any, H: Any, spectrum: WaveSpectrum, orders: Sequence[float],
                       resonances: Sequence[Any], subtract_poles: bool, interpolation: str,
                       energy_tolerance: float) -> tuple[np.ndarray, np.ndarray]:
    """Return (moments, background-only moments), both (k,) float."""
    if not isinstance(spectrum, WaveSpectrum):
        raise TypeError(f"spectrum must be a WaveSpectrum, got {type(spectrum).__name__}")
    if interpolation not in _INTERPOLATIONS:
        raise ValueError(f"interpolation must be one of {_INTERPOLATIONS}, got {interpolation!r}")
    om, h = _validate_grid(omega, H)
    poles = [_as_pole(p) for p in resonances]
    a, b = float(om[0]), float(om[-1])

    outside = spectrum.energy_fraction_outside(a, b)
    if outside > energy_tolerance:
        warnings.warn(
            f"{outside:.2%} of the wave energy of {spectrum!r} lies outside the frequency grid "
            f"[{a:.4g}, {b:.4g}] rad/s (tolerance {energy_tolerance:.2%}); the response moments "
            "are truncated to the grid",
            SpectralGridWarning, stacklevel=3,
        )

    if poles and subtract_poles:
        h = h.astype(complex) - sum(p(om) for p in poles)

    # Breaks at the poles and at the spectral peak (JONSWAP's sigma jumps there).
    inner = [v for v in [spectrum.peak_frequency] + [p.omega_r for p in poles] if a < v < b]
    breaks = np.unique(np.concatenate([om, inner])) if inner else om
    x, w = _nodes(breaks, spectrum.peak_frequency)
    s = spectrum(x)
    LOG.debug("response moments: %d grid points, %d poles, %d quadrature nodes", om.size, len(poles), x.size)

    h2 = _Interp(om, np.abs(h) ** 2, interpolation)
    h2_nodes = np.maximum(h2(x), 0.0)
    hb = _Interp(om, h, interpolation) if poles else None
    hb_nodes = hb(x) if hb is not None else None

    out = np.empty(len(orders))
    bg = np.empty(len(orders))
    for i, n in enumerate(orders):
        fn_nodes = s * x**n
        m_bg = float(np.sum(w * h2_nodes * fn_nodes))
        m = m_bg

        def f_n(t: np.ndarray, n: float = n) -> np.ndarray:
            return spectrum(t) * t**n

        for k, pk in enumerate(poles):
            # Cross term 2 Re[conj(H_bg) R_k / (w - w_pk)] S w^n.
            def g(t: np.ndarray, f_n: Callable = f_n) -> np.ndarray:
                return np.conj(hb(t)) * f_n(t)

            g_nodes = np.conj(hb_nodes) * fn_nodes
            m += 2.0 * (pk.residue * _cauchy_integral(g, g_nodes, x, w, pk.omega_p, a, b)).real
            # Pole-pole terms conj(R_j) R_k / ((w - conj w_pj)(w - w_pk)) by partial fractions.
            for pj in poles:
                za, zb = pj.omega_p.conjugate(), pk.omega_p
                ja = _cauchy_integral(f_n, fn_nodes, x, w, za, a, b)
                jb = _cauchy_integral(f_n, fn_nodes, x, w, zb, a, b)
                m += (pj.residue.conjugate() * pk.residue * (ja - jb) / (za - zb)).real
        out[i] = m
        bg[i] = m_bg
    return out, bg


def response_moments(omega: Any, H: Any, spectrum: WaveSpectrum, *, orders: Sequence[float] = (0, 1, 2, 4),
                     resonances: Sequence[Any] = (), subtract_poles: bool = True,
                     interpolation: str = "cubic",
                     energy_tolerance: float = ENERGY_OUTSIDE_TOLERANCE) -> np.ndarray:
    r"""Moments of the response spectrum ``S_R = |H|^2 S_eta`` over the grid range.

    ``m_n = int_{w_0}^{w_{N-1}} w^n |H(w)|^2 S_eta(w) dw``.

    Quadrature: ``|H|^2`` (or, with poles, the background ``H_bg``) is interpolated
    between the samples (not-a-knot cubic spline by default, clipped at 0; or
    monotone PCHIP, which never overshoots; or piecewise linear), and
    the product with the exact spectrum is integrated by composite 8-point
    Gauss-Legendre on sub-intervals no wider than 2.5% of ``max(w_p, w)``.
    The spectrum is thus resolved whatever the grid; the accuracy is that of
    the interpolated ``|H|^2``.

    Poles (near-trapped resonances): with ``H = H_bg + sum_k R_k/(w - w_k)``,

    ``|H|^2 = |H_bg|^2 + 2 Re sum_k conj(H_bg) R_k/(w - w_k)
    + sum_{j,k} conj(R_j) R_k / ((w - conj w_j)(w - w_k))``.

    The last sum is split by partial fractions,
    ``1/((w - a)(w - b)) = [1/(w - a) - 1/(w - b)] / (a - b)``, into Cauchy
    integrals ``int_{w_0}^{w_{N-1}} f(w)/(w - z) dw`` with ``f = S w^n`` known
    analytically; the cross term is one such integral with
    ``f = conj(H_bg) S w^n``. Each is evaluated in closed form after subtracting
    the linear Taylor polynomial of ``f`` at ``c = Re z`` (see ``_cauchy_integral``),
    leaving a remainder that is smooth on the scale of the grid. For one pole
    (``w_p = w_r - i Gamma``, ``Gamma = w_r/(2Q)``, ``f = S w^n``, ``d = w - w_r``,
    grid ``[a, b]``) this is exactly

    ``int |R|^2 f / (d^2 + Gamma^2) dw = |R|^2 { (f(w_r)/Gamma) [atan((b - w_r)/Gamma)
    - atan((a - w_r)/Gamma)] + (f'(w_r)/2) ln[((b - w_r)^2 + Gamma^2)/((a - w_r)^2 + Gamma^2)]
    + int (f - f(w_r) - f'(w_r) d) / (d^2 + Gamma^2) dw }``,

    whose leading term is ``pi |R|^2 S(w_r) w_r^n / Gamma`` (= ``2 pi Q |R|^2
    S(w_r) w_r^(n-1)``) for a pole well inside the grid; the remainder is
    O(Gamma/w_r) relative to it and is integrated numerically (error O(Gamma^2)).
    The cross term ``2 Re[R int conj(H_bg) S w^n / (w - w_p) dw]
    -> 2 Re[R (-i pi conj(H_bg(w_r)) S(w_r) w_r^n + PV int ...)]`` is O(|R|),
    i.e. O(sqrt(Gamma)) relative to the pole term when both contribute O(1) to
    m0, so it is not neglected. No grid point needs to be near the peak; a pole
    outside the grid contributes only its in-range tail.

    The pole and residue must be accurate: with ``subtract_poles=True`` an error
    ``dR`` leaves ``dR/(w - w_p)`` in the background samples, which the grid
    does not resolve.

    Parameters
    ----------
    omega : (N,) float, rad/s
        Strictly increasing frequencies where ``H`` is sampled (nonuniform allowed).
    H : (N,) complex or float, [response] per m of wave amplitude
        Transfer function samples (a magnitude is accepted when there are no poles;
        with poles and ``subtract_poles=True`` it must be the complex value).
    spectrum : WaveSpectrum
    orders : sequence of float
        Moment orders ``n``.
    resonances : sequence of PoleTerm
        Sharp poles of ``H`` treated analytically.
    subtract_poles : bool
        True: ``H`` is the total response and the pole parts are subtracted from
        the samples to obtain ``H_bg``. False: ``H`` already is ``H_bg``.
    interpolation : {"cubic", "pchip", "linear"}
        Interpolation of ``|H|^2`` (and of the complex ``H_bg`` for the pole cross
        terms) between samples. Prefer "pchip" when a peak is under-resolved.
    energy_tolerance : float
        Warn (:class:`SpectralGridWarning`) when a larger fraction of the wave
        ``m0`` lies outside ``[omega[0], omega[-1]]``.

    Returns
    -------
    (k,) float
        ``m_n`` for each order, [response]^2 (rad/s)^n.
    """
    m, _ = _moments_and_parts(omega, H, spectrum, tuple(orders), resonances, subtract_poles,
                              interpolation, energy_tolerance)
    return m


# ---------------------------------------------------------------------------
# Statistics
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class ResponseStatistics:
    r"""Short-term statistics of a narrow- or broad-band Gaussian response.

    Attributes
    ----------
    m0, m1, m2, m4 : float
        Response spectral moments, [R]^2 (rad/s)^n ([R] = unit of H times m).
    significant_amplitude : float, [R]
        ``2 sqrt(m0)`` (theory.md section 5; the mean of the highest third of the
        amplitudes of a Rayleigh-distributed narrow-band response).
    tz : float, s
        Mean zero up-crossing period ``2 pi sqrt(m0/m2)``.
    t1 : float, s
        Mean period ``2 pi m0/m1``.
    bandwidth : float
        ``epsilon = sqrt(1 - m2^2 / (m0 m4))`` [CLH56] (0: narrow band, 1: broad);
        ``m4`` is truncated at the grid's upper end and so is epsilon.
    resonant_fraction : float
        Share of ``m0`` due to the pole terms (including their cross terms with
        the background); 0 without resonances.
    duration : float or None, s
        Exposure time used for the maxima.
    n_cycles : float or None
        ``N = duration / tz``, the number of response cycles (zero up-crossings).
    mpm : float or None, [R]
        Most probable maximum amplitude of ``N`` Rayleigh amplitudes [LH52]:
        ``sqrt(2 m0 ln N)`` (the mode of the largest of N for large N; it is
        exceeded with probability ``1 - (1 - 1/N)^N ~ 1 - 1/e = 0.63``).
    mpm_ochi : float or None, [R]
        Ochi's bandwidth-corrected probable extreme value [O73]
        ``sqrt(2 m0 ln(2 sqrt(1 - eps^2) / (1 + sqrt(1 - eps^2)) N))``,
        equal to ``mpm`` for ``eps -> 0`` and smaller for broad-band responses.
    """

    m0: float
    m1: float
    m2: float
    m4: float
    significant_amplitude: float
    tz: float
    t1: float
    bandwidth: float
    resonant_fraction: float = 0.0
    duration: float | None = None
    n_cycles: float | None = None
    mpm: float | None = None
    mpm_ochi: float | None = None

    @property
    def significant_double_amplitude(self) -> float:
        """``4 sqrt(m0)``: significant double (crest-to-trough) amplitude, [R]."""
        return 2.0 * self.significant_amplitude

    @property
    def rms(self) -> float:
        """Standard deviation ``sqrt(m0)``, [R]."""
        return math.sqrt(self.m0)


def _safe_ratio(num: float, den: float) -> float:
    return num / den if den > 0.0 else math.nan


def response_statistics(omega: Any, H: Any, spectrum: WaveSpectrum, *, resonances: Sequence[Any] = (),
                        duration: float | None = None, subtract_poles: bool = True,
                        interpolation: str = "cubic",
                        energy_tolerance: float = ENERGY_OUTSIDE_TOLERANCE) -> ResponseStatistics:
    """Statistics of the response ``|H|^2 S_eta`` in one sea state.

    Parameters
    ----------
    omega : (N,) float, rad/s
        Strictly increasing frequency grid of ``H``.
    H : (N,) complex or float, [R] per m wave amplitude
        Transfer function samples.
    spectrum : WaveSpectrum
        Sea state.
    resonances : sequence of PoleTerm
        Sharp poles treated analytically (see :func:`response_moments`).
    duration : float, s, optional
        Exposure time for the most probable maximum (e.g. 10800 for 3 h). Must
        exceed ``tz``.
    subtract_poles, interpolation, energy_tolerance
        See :func:`response_moments`.

    Returns
    -------
    ResponseStatistics
    """
    m, bg = _moments_and_parts(omega, H, spectrum, (0, 1, 2, 4), resonances, subtract_poles,
                               interpolation, energy_tolerance)
    m0, m1, m2, m4 = (float(v) for v in m)
    if m0 < 0.0:
        raise ValueError(f"negative response m0={m0!r}: the pole terms are inconsistent with H")
    tz = 2.0 * math.pi * math.sqrt(_safe_ratio(m0, m2)) if m2 > 0.0 else math.nan
    t1 = 2.0 * math.pi * _safe_ratio(m0, m1)
    ratio = _safe_ratio(m2 * m2, m0 * m4)
    eps = math.sqrt(max(0.0, 1.0 - ratio)) if math.isfinite(ratio) else math.nan
    frac = (m0 - float(bg[0])) / m0 if m0 > 0.0 else 0.0
    n_cycles = mpm = mpm_ochi = None
    if duration is not None:
        duration = _check_positive("response_statistics", "duration", duration)
        n_cycles = duration / tz
        if not n_cycles > 1.0:
            raise ValueError(f"response_statistics: duration={duration!r} s must exceed Tz={tz!r} s")
        mpm = math.sqrt(2.0 * m0 * math.log(n_cycles))
        q = math.sqrt(1.0 - eps * eps) if math.isfinite(eps) else 1.0
        arg = 2.0 * q / (1.0 + q) * n_cycles
        mpm_ochi = math.sqrt(2.0 * m0 * math.log(arg)) if arg > 1.0 else 0.0
    return ResponseStatistics(
        m0=m0, m1=m1, m2=m2, m4=m4, significant_amplitude=2.0 * math.sqrt(m0), tz=tz, t1=t1,
        bandwidth=eps, resonant_fraction=frac, duration=duration, n_cycles=n_cycles, mpm=mpm,
        mpm_ochi=mpm_ochi,
    )


@dataclass(frozen=True)
class HsSweep:
    """Response statistics against significant wave height (the report's Figs. 20-22).

    Attributes
    ----------
    hs : (k,) float, m
        Significant wave heights.
    significant_amplitude : (k,) float, [R]
        ``2 sqrt(m0)`` of the response at each Hs.
    tz : (k,) float, s
        Mean zero up-crossing period of the response.
    mpm : (k,) float or None, [R]
        Most probable maximum over ``duration`` (None without a duration).
    statistics : tuple of ResponseStatistics
        Full statistics, one per Hs.
    """

    hs: np.ndarray
    significant_amplitude: np.ndarray
    tz: np.ndarray
    mpm: np.ndarray | None
    statistics: tuple[ResponseStatistics, ...]


def significant_amplitude_vs_hs(omega: Any, H: Any, spectrum_factory: Callable[[float], WaveSpectrum],
                                hs_values: Any, **kwargs: Any) -> HsSweep:
    """Significant response amplitude against Hs.

    For a one-parameter family (Pierson-Moskowitz, as in the report) the spectral
    shape changes with Hs (``Tp ~ sqrt(Hs)``), so the curve is not a straight line.

    Parameters
    ----------
    omega : (N,) float, rad/s
    H : (N,) complex or float, [R] per m wave amplitude
    spectrum_factory : callable
        ``hs -> WaveSpectrum``, e.g. ``PiersonMoskowitz`` or
        ``lambda hs: Jonswap(hs, tp=10.0)``.
    hs_values : (k,) float, m
    **kwargs
        Passed to :func:`response_statistics` (``resonances``, ``duration``, ...).

    Returns
    -------
    HsSweep
    """
    hs = np.atleast_1d(np.asarray(hs_values, dtype=float))
    if hs.ndim != 1 or hs.size == 0:
        raise ValueError(f"hs_values must be a non-empty 1-D array, got shape {hs.shape}")
    stats = tuple(response_statistics(omega, H, spectrum_factory(float(v)), **kwargs) for v in hs)
    mpm = None
    if kwargs.get("duration") is not None:
        mpm = np.array([s.mpm for s in stats])
    return HsSweep(
        hs=hs,
        significant_amplitude=np.array([s.significant_amplitude for s in stats]),
        tz=np.array([s.tz for s in stats]),
        mpm=mpm,
        statistics=stats,
    )

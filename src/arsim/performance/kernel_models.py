"""BADA 3 and OpenAP for one aircraft at a time, compiled: what the step kernel calls.

The same formulas as :mod:`arsim.performance.bada3` (the paper's Algorithms 1-2),
:mod:`arsim.performance.climb`, :mod:`arsim.atmosphere` and :mod:`~arsim.performance.
openap_model` (OpenAP's own drag, thrust and fuel-flow code), written on scalars in the
same operation order, so the kernel and the numpy path agree to rounding. One difference
cannot be removed: numpy computes pow, exp, log, tan, atan and atan2 with its SIMD
(AVX-512/SVML) routines where the CPU has them, numba with the C library's; the two
differ in the last bit for a few inputs in a hundred (``tests/test_kernel.py`` bounds
what that does to whole runs; without AVX-512 the two agree to the bit). And OpenAP,
given one aircraft, hands its lift coefficient back as a Python float whose ``cl**2`` is
C's pow(), not the ``cl * cl`` it computes on arrays and the kernel always computes.

A model is a row of coefficients (:func:`coefficient_row`): column 0 its kind (BADA 3 or
OpenAP), then the kind's coefficients at the indices below. A model of any other class,
including a subclass of the two (it may override a formula), has no row: the fleet then
takes the numpy path.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from arsim import atmosphere as isa
from arsim.arrays import FloatArray
from arsim.units import FPM, FT, G0, KT, MIN

NCOEF = 40
"""Width of a coefficient row."""
KIND, BADA3, OPENAP = 0, 0.0, 1.0

# BADA 3 row: engine 0 jet, 1 turboprop, 2 piston or electric; cd0, cd2 by CR, IC, AP.
B_ENGINE, B_STRICT, B_S, B_CD0, B_CD2, B_CTC, B_CF1, B_CF2, B_CF3, B_CF4, B_CFCR = (
    1, 2, 3, 4, 7, 10, 15, 16, 17, 18, 19)  # fmt: skip
CLIMB_RATE, DESCENT_RATE, IDLE_ALT = 1.0, -1.0, 2000.0 * FT  # as in bada3.py
PROBE_RATE = 1.0  # climb.PROBE_RATE

# OpenAP row: openap.aero's constants, drag polars (clean, flaps 10, flaps 20 without and
# with gear), thrust and fuel-flow data.
(O_KTS, O_FT, O_FPM, O_G0, O_R, O_P0, O_RHO0, O_T0, O_GAMMA, O_BETA, O_S, O_CD0, O_K,
 O_CD0_IC, O_K_IC, O_CD0_AP, O_CD0_AP_GEAR, O_K_AP, O_GEAR_BELOW, O_H10, O_HCR, O_MACH_CR,
 O_FCR, O_TO_MAX, O_TO_CZ, O_TO_CX, O_FF_NENG, O_FF_MAX, O_FF_SCALE, O_C1, O_C2, O_C3,
 O_LOGC1_C2, O_LOG_EXP50, O_TO_NENG) = range(1, 36)  # fmt: skip

SUPPORTED = ("Bada3Performance", "OpenapPerformance")


def coefficient_row(model: object) -> FloatArray | None:
    """The kernel's coefficients of ``model``, or None when the kernel does not know it."""
    from arsim.performance.bada3 import Bada3Performance
    from arsim.performance.openap_model import OpenapPerformance

    if type(model) is Bada3Performance:
        return _bada3_row(model)
    if type(model) is OpenapPerformance:
        try:
            return _openap_row(model)
        except (AttributeError, KeyError, TypeError, ValueError):  # an OpenAP we cannot read
            return None
    return None


def _bada3_row(model: Any) -> FloatArray:
    c = model.coefficients
    row = np.zeros(NCOEF)
    row[KIND] = BADA3
    row[B_ENGINE] = {"JET": 0.0, "TURBOPROP": 1.0}.get(c.engine_type, 2.0)
    row[B_STRICT] = float(model.strict_paper)
    row[B_S] = c.wing_area
    row[B_CD0 : B_CD0 + 3], row[B_CD2 : B_CD2 + 3] = model._cd0, model._cd2
    row[B_CTC : B_CTC + 5] = c.ctc
    row[B_CTC + 4] = max(c.ctc[4], 0.0)  # bada3.max_climb_thrust's max(c5, 0)
    row[B_CF1], row[B_CF2], row[B_CF3], row[B_CF4], row[B_CFCR] = (
        c.cf1, c.cf2, c.cf3, c.cf4, c.cfcr)  # fmt: skip
    return row


def _openap_row(model: Any) -> FloatArray:
    """OpenAP's data as its code uses it (numpy's arithmetic for the constants it computes)."""
    from openap import aero

    from arsim.performance.openap_model import GEAR_DOWN_BELOW

    drag, thrust, fuel = model._drag, model._thrust, model._fuel
    row = np.zeros(NCOEF)
    row[KIND] = OPENAP
    row[O_KTS : O_BETA + 1] = (aero.kts, aero.ft, aero.fpm, aero.g0, aero.R, aero.p0,
                               aero.rho0, aero.T0, aero.gamma, aero.beta)  # fmt: skip
    polar, ac = drag.polar, drag.aircraft
    row[O_S], row[O_CD0], row[O_K] = ac["wing"]["area"], polar["clean"]["cd0"], polar["clean"]["k"]

    def flapped(flap_deg: float, gear: bool) -> tuple[float, float]:  # openap Drag.nonclean
        flap = np.array([flap_deg])
        cd0, k = polar["clean"]["cd0"], polar["clean"]["k"]
        f = polar["flaps"]
        d_flap = f["lambda_f"] * (f["cf/c"]) ** 1.38 * (f["Sf/S"]) * np.sin(flap * np.pi / 180) ** 2
        mtow = ac["limits"]["MTOW"]
        d_gear = mtow * aero.g0 / ac["wing"]["area"] * 3.16e-5 * mtow ** (-0.215) if gear else 0
        d_e = (0.0046 if ac["engine"]["mount"] == "rear" else 0.0026) * flap
        ar = ac["wing"]["span"] ** 2 / ac["wing"]["area"]
        return float((cd0 + d_flap + d_gear)[0]), float((1 / (1 / k + np.pi * ar * d_e))[0])

    row[O_CD0_IC], row[O_K_IC] = flapped(10.0, False)
    row[O_CD0_AP], row[O_K_AP] = flapped(20.0, False)
    row[O_CD0_AP_GEAR] = flapped(20.0, True)[0]
    row[O_GEAR_BELOW] = GEAR_DOWN_BELOW
    row[O_H10], row[O_HCR] = 10000 * aero.ft, thrust.cruise_alt * aero.ft
    row[O_MACH_CR], row[O_FCR] = thrust.cruise_mach, thrust.eng_cruise_thrust * thrust.eng_number
    bpr = thrust.eng_bpr
    row[O_TO_MAX], row[O_TO_NENG] = thrust.eng_max_thrust, thrust.eng_number
    gas = 0.0606 * bpr + 0.6337  # Thrust.takeoff's G0
    row[O_TO_CZ] = 0.377 * (1 + bpr) / np.sqrt((1 + 0.82 * bpr) * gas)
    row[O_TO_CX] = 0.23 + 0.19 * np.sqrt(bpr)
    row[O_FF_NENG], row[O_FF_MAX] = fuel.aircraft["engine"]["number"], fuel.engine["max_thrust"]
    law = fuel.func_fuel  # FuelFlow's fuel law, a lambda over c1, c2, c3 and scale
    cells = dict(zip(law.__code__.co_freevars, (c.cell_contents for c in law.__closure__),
                     strict=True))  # fmt: skip
    c1, c2, c3 = cells["c1"], cells["c2"], cells["c3"]
    row[O_FF_SCALE], row[O_C1], row[O_C2], row[O_C3] = cells["scale"], c1, c2, c3
    row[O_LOGC1_C2], row[O_LOG_EXP50] = np.log(c1) / c2, np.log(1 + np.exp(50))
    return row


# -- helpers with numpy's semantics (NaN propagates) --------------------------------------


@njit(inline="always")
def nmax(a: float, b: float) -> float:
    """np.maximum(a, b): NaN if either is."""
    return a if (a >= b or a != a) else b


@njit(inline="always")
def nmin(a: float, b: float) -> float:
    """np.minimum(a, b): NaN if either is."""
    return a if (a <= b or a != a) else b


@njit(inline="always")
def clip(x: float, lo: float, hi: float) -> float:
    """np.minimum(np.maximum(x, lo), hi)."""
    return nmin(nmax(x, lo), hi)


# -- ISA and BADA 3 -------------------------------------------------------------------------

_P_EXP = -G0 / (isa.BETA_T * isa.R_AIR)
_STRAT = -G0 / (isa.R_AIR * isa.T_TROP)


@njit
def density(alt: float, delta_temp_k: float) -> float:
    """ISA density rho = p(Hp) / (R (T0 + dT + beta min(Hp, 11 km))), kg/m^3 (alt m, dT K)."""
    low = nmin(alt, isa.H_TROP)
    if alt <= isa.H_TROP:
        p = isa.P0 * math.pow((isa.T0 + isa.BETA_T * low) / isa.T0, _P_EXP)
    else:
        p = isa.P_TROP * math.exp(_STRAT * (alt - isa.H_TROP))
    return p / (isa.R_AIR * (isa.T0 + delta_temp_k + isa.BETA_T * low))


@njit
def configuration(alt_rate: float) -> int:
    """Algorithm 1's polar: IC (1) if h_dot >= 1 m/s, AP (2) if h_dot <= -1 m/s, else CR (0)."""
    if alt_rate >= CLIMB_RATE:
        return 1
    if alt_rate <= DESCENT_RATE:
        return 2
    return 0


@njit
def bada3_thrust(c: FloatArray, tas: float, tas_rate: float, gamma: float, alt_rate: float,
                 mass: float, bank: float, rho: float) -> float:  # fmt: skip
    """T = (CD0 + CD2 C_L^2) 1/2 rho V^2 S + m (g h_dot / V + V_dot), N (Algorithm 1)."""
    q_s = 0.5 * rho * tas * tas * c[B_S]
    cl = mass * G0 * math.cos(gamma) / (math.cos(bank) * q_s)
    code = configuration(alt_rate)
    drag = (c[B_CD0 + code] + c[B_CD2 + code] * cl * cl) * (0.5 * rho * tas * tas * c[B_S])
    return drag + mass * (G0 * alt_rate / tas + tas_rate)


@njit
def bada3_max_climb_thrust(c: FloatArray, alt: float, tas: float, delta_temp_k: float) -> float:
    """BADA 3 maximum climb thrust, N: jet Ctc1 (1 - Hp/Ctc2 + Ctc3 Hp^2) (Hp ft) (1 - dT corr)."""
    h_ft, v_kt = alt / FT, tas / KT
    c1, c2, c3, c4, c5 = c[B_CTC], c[B_CTC + 1], c[B_CTC + 2], c[B_CTC + 3], c[B_CTC + 4]
    engine = c[B_ENGINE]
    if engine == 0.0:
        t_isa = c1 * (1.0 - h_ft / c2 + c3 * h_ft * h_ft)
    elif engine == 1.0:
        t_isa = c1 / v_kt * (1.0 - h_ft / c2) + c3
    else:
        t_isa = c1 * (1.0 - h_ft / c2) + c3 / v_kt
    return t_isa * (1.0 - clip(c5 * (delta_temp_k - c4), 0.0, 0.4))


@njit
def bada3_fuel_flow(c: FloatArray, tas: float, alt: float, alt_rate: float, thrust: float) -> float:
    """Fuel flow, kg/s (Algorithm 2): jet Cf1 (1 + V_kt/Cf2) T_kN / 60, idle Cf3 (1 - Hp/Cf4)/60."""
    v_kt, t_kn, h_ft = tas / KT, thrust / 1000.0, alt / FT
    engine = c[B_ENGINE]
    if engine == 0.0:
        nominal = c[B_CF1] * (1.0 + v_kt / c[B_CF2]) * t_kn / MIN
    elif engine == 1.0:
        nominal = c[B_CF1] * (1.0 - v_kt / c[B_CF2]) * (v_kt / 1000.0) * t_kn / MIN
    else:
        nominal = c[B_CF1] / MIN
    idle = c[B_CF3] * (1.0 - h_ft / c[B_CF4]) / MIN if engine != 2.0 else c[B_CF3] / MIN
    if c[B_STRICT] == 0.0:
        if alt_rate > DESCENT_RATE and alt_rate < CLIMB_RATE:
            nominal = nominal * c[B_CFCR]
        nominal = nmax(nominal, idle)
    return nominal if (alt_rate >= 0.0 or alt < IDLE_ALT) else idle


# -- OpenAP (openap's aero, drag, thrust and fuel modules, on scalars) ----------------------


@njit
def _oa_atmos(c: FloatArray, h: float, dtemp: float) -> tuple[float, float, float]:
    """openap.aero.atmos: (p Pa, rho kg/m^3, T K) at h m, dT clipped to [-25, 15] K."""
    dt = clip(dtemp, -25.0, 15.0)
    t0_shift = c[O_T0] + dt
    temp = nmax(t0_shift + c[O_BETA] * h, 216.65 + dt)
    rho = c[O_RHO0] * math.pow(temp / t0_shift, 4.256848030018761)
    rho = rho * math.exp(-nmax(0.0, h - 11000.0) / 6341.552161)
    return rho * c[O_R] * temp, rho, temp


@njit
def _oa_vsound(c: FloatArray, h: float, dtemp: float) -> float:
    """a = sqrt(gamma R T), m/s."""
    return math.sqrt(c[O_GAMMA] * c[O_R] * _oa_atmos(c, h, dtemp)[2])


@njit
def _oa_tas2cas(c: FloatArray, v: float, h: float, dtemp: float) -> float:
    """CAS, m/s: q = p ((1 + rho V^2/(7 p))^3.5 - 1), sqrt(7 p0/rho0 ((q/p0 + 1)^(2/7) - 1))."""
    p, rho, _ = _oa_atmos(c, h, dtemp)
    qdyn = p * (math.pow(1.0 + rho * v * v / (7.0 * p), 3.5) - 1.0)
    return math.sqrt(7.0 * c[O_P0] / c[O_RHO0] * (math.pow(qdyn / c[O_P0] + 1.0, 2.0 / 7.0) - 1.0))


@njit
def openap_drag(c: FloatArray, tas: float, alt: float, alt_rate: float, mass: float,
                bank: float, delta_temp_k: float) -> float:  # fmt: skip
    """D = (CD0 + k C_L^2) 1/2 rho V^2 S, N, OpenAP's polar of Algorithm 1's configuration."""
    code = configuration(alt_rate)
    if code == 0:
        cd0, k = c[O_CD0], c[O_K]
    elif code == 1:
        cd0, k = c[O_CD0_IC], c[O_K_IC]
    else:
        cd0 = c[O_CD0_AP_GEAR] if alt < c[O_GEAR_BELOW] else c[O_CD0_AP]
        k = c[O_K_AP]
    m = mass / math.cos(bank)
    v = tas / KT * c[O_KTS]
    h = alt / FT * c[O_FT]
    gamma = math.atan2(alt_rate / FPM * c[O_FPM], v)
    q_s = nmax(0.5 * _oa_atmos(c, h, delta_temp_k)[1] * (v * v) * c[O_S], 1e-3)
    cl = m * c[O_G0] * math.cos(gamma) / q_s
    return (cd0 + k * (cl * cl)) * q_s


@njit
def openap_max_climb_thrust(c: FloatArray, alt: float, tas: float, delta_temp_k: float) -> float:
    """OpenAP's climb thrust at 2000 ft/min, N (Bartel and Young 2008, its three segments)."""
    roc = 2000.0
    alt_ft = alt / FT
    h = alt_ft * c[O_FT]
    v = nmax(10.0, tas / KT) * c[O_KTS]
    mach = v / _oa_vsound(c, h, delta_temp_k)
    vcas = _oa_tas2cas(c, v, h, delta_temp_k)
    p = _oa_atmos(c, h, delta_temp_k)[0]
    p10 = _oa_atmos(c, c[O_H10], delta_temp_k)[0]
    pcr = _oa_atmos(c, c[O_HCR], delta_temp_k)[0]
    fcr = c[O_FCR]
    vcas_ref = _oa_tas2cas(c, c[O_MACH_CR] * _oa_vsound(c, c[O_HCR], delta_temp_k), c[O_HCR],
                           delta_temp_k)  # fmt: skip
    if alt_ft > 30000:
        d = -0.4204 * (mach / c[O_MACH_CR]) + 1.0824
        ratio = d * math.log(p / pcr) + math.pow(mach / c[O_MACH_CR], -0.11)
    else:
        a = math.pow(vcas / vcas_ref, -0.1)
        n = 2.667e-05 * roc + 0.8633
        if alt_ft > 10000:
            ratio = a * math.pow(p / pcr, -0.355 * (vcas / vcas_ref) + n)
        else:
            f10 = fcr * a * math.pow(p10 / pcr, -0.355 * (vcas / vcas_ref) + n)
            vr = vcas / vcas_ref
            m = -1.2043e-1 * vr - 8.8889e-9 * (roc * roc) + 2.4444e-5 * roc + 4.7379e-1
            ratio = m * (p / pcr) + (f10 / fcr - m * (p10 / pcr))
    return ratio * fcr


@njit
def openap_idle_thrust(c: FloatArray, alt: float, tas: float) -> float:
    """OpenAP's idle descent thrust, 0.07 of its take-off thrust at (V, h), N."""
    mach = tas / KT * c[O_KTS] / _oa_vsound(c, 0.0, 0.0)
    dp = _oa_atmos(c, alt / FT * c[O_FT], 0.0)[0] / c[O_P0]
    dp2, dp3 = dp * dp, math.pow(dp, 3.0)
    big_a = -0.4327 * dp2 + 1.3855 * dp + 0.0472
    big_z = 0.9106 * dp3 - 1.7736 * dp2 + 1.8697 * dp
    big_x = 0.1377 * dp3 - 0.4374 * dp2 + 1.3003 * dp
    ratio = big_a - c[O_TO_CZ] * big_z * mach + c[O_TO_CX] * big_x * (mach * mach)
    return 0.07 * (ratio * c[O_TO_MAX] * c[O_TO_NENG])


@njit
def openap_fuel_flow(c: FloatArray, tas: float, alt: float, thrust: float) -> float:
    """OpenAP's fuel flow at max(T, idle), kg/s: s (c1 - exp(-c2 (x e^(c3 x) - ln(c1)/c2)))."""
    t = nmax(thrust, openap_idle_thrust(c, alt, tas))
    ratio = (t / c[O_FF_NENG]) / c[O_FF_MAX]
    low = math.log(1 + math.exp(50 * (ratio - 0.03)))
    high = math.log(1 + math.exp(45 * (ratio - 1.2)))
    ratio = (low - high) / c[O_LOG_EXP50] + 0.03  # the smooth limits of 0.03 and 1
    flow = c[O_FF_SCALE] * (c[O_C1] - math.exp(-c[O_C2] * (ratio * math.exp(c[O_C3] * ratio)
                                                           - c[O_LOGC1_C2])))  # fmt: skip
    return flow * c[O_FF_NENG]


# -- the interface the kernel calls ------------------------------------------------------------


@njit
def thrust(c: FloatArray, tas: float, tas_rate: float, gamma: float, alt: float, alt_rate: float,
           mass: float, bank: float, delta_temp_k: float, rho: float) -> float:  # fmt: skip
    """Required thrust T = D + m (g h_dot / V + V_dot), N, of the row's model."""
    if c[KIND] == BADA3:
        return bada3_thrust(c, tas, tas_rate, gamma, alt_rate, mass, bank, rho)
    drag = openap_drag(c, tas, alt, alt_rate, mass, bank, delta_temp_k)
    return drag + mass * (G0 * alt_rate / tas + tas_rate)


@njit
def max_climb_rate(c: FloatArray, tas: float, tas_rate: float, alt: float, mass: float,
                   bank: float, delta_temp_k: float, rho: float) -> float:  # fmt: skip
    """h_dot = (T_max - D) V / (m g) - V V_dot / g, m/s, D with the climb polar (climb.py)."""
    climbing = thrust(c, tas, 0.0, 0.0, alt, PROBE_RATE, mass, bank, delta_temp_k, rho)
    drag = climbing - mass * G0 * PROBE_RATE / tas
    if c[KIND] == BADA3:
        t_max = bada3_max_climb_thrust(c, alt, tas, delta_temp_k)
    else:
        t_max = openap_max_climb_thrust(c, alt, tas, delta_temp_k)
    return (t_max - drag) * tas / (mass * G0) - tas * tas_rate / G0


@njit
def fuel_flow(c: FloatArray, tas: float, alt: float, alt_rate: float, thrust: float) -> float:
    """Fuel flow, kg/s, of the row's model at the thrust (N)."""
    if c[KIND] == BADA3:
        return bada3_fuel_flow(c, tas, alt, alt_rate, thrust)
    return openap_fuel_flow(c, tas, alt, thrust)

"""Classic baselines for the fuzzy PD (chapter section 5.5.1).

- :class:`PID` -- discrete P/PI/PD/PID [4.31]-[4.34] with output limits and
  anti-windup (conditional integration); :func:`P`, :func:`PI`, :func:`PD` build the
  special cases;
- :class:`StateFeedback` -- u = -(k1 x1 + ... + kn xn) [4.35];
- :class:`DiscreteStateSpace` -- plants x+ = A x + B u, y = C x + D u [4.24]-[4.27],
  from matrices, from a continuous model by zero-order hold, or from a difference
  equation [4.26].
"""

from dany._dany import PID, DiscreteStateSpace, StateFeedback

__all__ = ["P", "PD", "PI", "PID", "DiscreteStateSpace", "StateFeedback"]


def P(kp: float, *, dt: float) -> PID:
    """A proportional controller u = Kp e [4.31].

    Parameters
    ----------
    kp : float
        Proportional gain [output unit / error unit], >= 0.
    dt : float
        Sampling period in [s], > 0.
    """
    return PID(kp, dt=dt)


def PI(kp: float, ki: float, *, dt: float) -> PID:
    """A PI controller u = Kp e + Ki int(e) dt [4.32].

    Parameters
    ----------
    kp : float
        Proportional gain [output unit / error unit], >= 0.
    ki : float
        Integral gain [output unit / (error unit s)], >= 0.
    dt : float
        Sampling period in [s], > 0.
    """
    return PID(kp, ki, dt=dt)


def PD(kp: float, kd: float, *, dt: float) -> PID:
    """A PD controller u = Kp e + Kd de/dt [4.33].

    Parameters
    ----------
    kp : float
        Proportional gain [output unit / error unit], >= 0.
    kd : float
        Derivative gain [output unit s / error unit], >= 0.
    dt : float
        Sampling period in [s], > 0.
    """
    return PID(kp, 0.0, kd, dt=dt)

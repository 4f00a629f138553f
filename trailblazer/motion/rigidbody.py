"""Rigid-body kinematics and dynamics: quaternions, direction cosines, Euler's equations.

Conventions (those of NASA TN D-641, ref. 16 of the note, and of the NESC check-cases,
NASA/TM-2015-218675):

- A quaternion ``q = (q0, q1, q2, q3)`` is scalar first and rotates body-frame vectors into
  the inertial frame: ``v_i = C(q) v_b`` with ``C`` from :func:`dcm_from_quaternion`.
- Body axes: x forward (out of the nose), y right, z down.
- Euler angles are the aerospace 3-2-1 sequence (yaw psi, pitch theta, roll phi) of the
  body relative to a reference frame (local north-east-down for outputs).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from trailblazer.validate import check_greater

__all__ = [
    "MassProperties",
    "quaternion_multiply",
    "quaternion_derivative",
    "quaternion_from_dcm",
    "dcm_from_quaternion",
    "dcm_from_euler_321",
    "euler_321_from_dcm",
    "angular_acceleration",
    "rotational_kinetic_energy",
]


@dataclass(frozen=True)
class MassProperties:
    """Mass and principal moments of inertia about the centre of mass (SI).

    Parameters
    ----------
    mass_kg : float
        Mass, kg, > 0.
    inertia_kg_m2 : tuple of float
        Principal moments (Ixx, Iyy, Izz) about body x, y, z, kg m^2, each > 0 and obeying
        the triangle inequality of a real body (each moment <= the sum of the other two).
    """

    mass_kg: float
    inertia_kg_m2: tuple[float, float, float]

    def __post_init__(self):
        check_greater("mass_kg", self.mass_kg, 0.0)
        inertia = tuple(float(v) for v in self.inertia_kg_m2)
        if len(inertia) != 3:
            raise ValueError(f"inertia_kg_m2 must have 3 principal moments, got {len(inertia)}")
        for name, value in zip(("Ixx", "Iyy", "Izz"), inertia, strict=True):
            check_greater(f"inertia_kg_m2 {name}", value, 0.0)
        a, b, c = inertia
        if a > b + c or b > a + c or c > a + b:
            raise ValueError(
                f"inertia_kg_m2 {inertia} violates the triangle inequality of a rigid body "
                "(each principal moment must be <= the sum of the other two)"
            )
        object.__setattr__(self, "inertia_kg_m2", inertia)


def quaternion_multiply(a, b):
    """Hamilton product ``a * b`` of scalar-first quaternions (arrays of shape (4,))."""
    a0, a1, a2, a3 = a
    b0, b1, b2, b3 = b
    return np.array([
        a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
        a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
        a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
        a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0,
    ])


def quaternion_derivative(q, omega_body):
    """Time derivative of the body-to-inertial quaternion, dq/dt = q * (0, omega) / 2.

    Parameters
    ----------
    q : array_like, shape (4,)
        Body-to-inertial quaternion, scalar first.
    omega_body : array_like, shape (3,)
        Angular velocity of the body relative to inertial space in body axes, rad/s.
    """
    q0, q1, q2, q3 = q
    p, r_q, r = omega_body
    return 0.5 * np.array([-q1 * p - q2 * r_q - q3 * r, q0 * p + q2 * r - q3 * r_q,
                           q0 * r_q - q1 * r + q3 * p, q0 * r + q1 * r_q - q2 * p])


def dcm_from_quaternion(q):
    """Direction-cosine matrix C (body -> inertial) of a quaternion; ``q`` is normalised first."""
    q = np.asarray(q, dtype=float)
    q0, q1, q2, q3 = q / np.sqrt(q @ q)
    return np.array([
        [1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
        [2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1 * q1 + q3 * q3), 2 * (q2 * q3 - q0 * q1)],
        [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)],
    ])


def quaternion_from_dcm(c):
    """Unit quaternion (scalar first, q0 >= 0) of a body -> reference DCM (Shepperd's method)."""
    c = np.asarray(c, dtype=float)
    trace = np.trace(c)
    candidates = np.array([trace, c[0, 0], c[1, 1], c[2, 2]])
    k = int(np.argmax(candidates))
    if k == 0:
        s = 2.0 * np.sqrt(1.0 + trace)
        q = np.array([s / 4, (c[2, 1] - c[1, 2]) / s, (c[0, 2] - c[2, 0]) / s,
                      (c[1, 0] - c[0, 1]) / s])
    elif k == 1:
        s = 2.0 * np.sqrt(1.0 + 2 * c[0, 0] - trace)
        q = np.array([(c[2, 1] - c[1, 2]) / s, s / 4, (c[0, 1] + c[1, 0]) / s,
                      (c[0, 2] + c[2, 0]) / s])
    elif k == 2:
        s = 2.0 * np.sqrt(1.0 + 2 * c[1, 1] - trace)
        q = np.array([(c[0, 2] - c[2, 0]) / s, (c[0, 1] + c[1, 0]) / s, s / 4,
                      (c[1, 2] + c[2, 1]) / s])
    else:
        s = 2.0 * np.sqrt(1.0 + 2 * c[2, 2] - trace)
        q = np.array([(c[1, 0] - c[0, 1]) / s, (c[0, 2] + c[2, 0]) / s,
                      (c[1, 2] + c[2, 1]) / s, s / 4])
    q = q / np.linalg.norm(q)
    return -q if q[0] < 0 else q


def dcm_from_euler_321(yaw_rad, pitch_rad, roll_rad):
    """DCM (body -> reference) of aerospace 3-2-1 Euler angles psi, theta, phi (rad)."""
    cps, sps = np.cos(yaw_rad), np.sin(yaw_rad)
    cth, sth = np.cos(pitch_rad), np.sin(pitch_rad)
    cph, sph = np.cos(roll_rad), np.sin(roll_rad)
    # reference -> body is R1(phi) R2(theta) R3(psi); its transpose is body -> reference.
    ref_to_body = np.array([
        [cth * cps, cth * sps, -sth],
        [sph * sth * cps - cph * sps, sph * sth * sps + cph * cps, sph * cth],
        [cph * sth * cps + sph * sps, cph * sth * sps - sph * cps, cph * cth],
    ])
    return ref_to_body.T


def euler_321_from_dcm(c_body_to_ref):
    """Aerospace 3-2-1 Euler angles (yaw, pitch, roll) in rad of a body -> reference DCM.

    Accepts one matrix (3, 3) or a stack (n, 3, 3). Yaw and roll lie in (-pi, pi], pitch in
    [-pi/2, pi/2].
    """
    c = np.asarray(c_body_to_ref, dtype=float)
    # element (i, j) of reference -> body is c[j, i]
    yaw = np.arctan2(c[..., 1, 0], c[..., 0, 0])
    pitch = -np.arcsin(np.clip(c[..., 2, 0], -1.0, 1.0))
    roll = np.arctan2(c[..., 2, 1], c[..., 2, 2])
    return yaw, pitch, roll


def angular_acceleration(inertia_kg_m2, omega_body, moment_body):
    """Euler's equations for principal axes: d(omega)/dt = I^-1 (M - omega x I omega).

    Parameters
    ----------
    inertia_kg_m2 : array_like, shape (3,)
        Principal moments of inertia, kg m^2.
    omega_body : array_like, shape (3,)
        Body angular velocity relative to inertial space, rad/s, body axes.
    moment_body : array_like, shape (3,)
        Applied moment about the centre of mass, N m, body axes.
    """
    ixx, iyy, izz = inertia_kg_m2
    p, q, r = omega_body
    mx, my, mz = moment_body
    return np.array([(mx - (izz - iyy) * q * r) / ixx, (my - (ixx - izz) * r * p) / iyy,
                     (mz - (iyy - ixx) * p * q) / izz])


def rotational_kinetic_energy(inertia_kg_m2, omega_body):
    """Rotational kinetic energy (1/2) omega . I omega, J, for principal axes."""
    i = np.asarray(inertia_kg_m2, dtype=float)
    w = np.asarray(omega_body, dtype=float)
    return 0.5 * np.sum(i * w * w, axis=-1)

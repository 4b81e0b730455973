"""The switched-NMPC optimal control problem (paper eqs. (12), (16), (17)) in CasADi.

Multiple shooting over ``N`` intervals of ``Ts`` with RK4 on
:func:`shiplanding_env.dynamics.casadi_state_derivative` (the env's own equations).

To keep the problem stage-wise (what HPIPM's OCP structure needs) two standard
reformulations are used; neither changes the optimum:

* the stage state is augmented with the previous input, ``x~_k = [x_k, w_{k-1}]``, so
  the ``Delta u_k = u_k - u_{k-1}`` term of (16) couples only stage-k variables;
* the decision input is the normalised squared rotor speed ``w = Omega^2 / Omega_max^2``
  with ``u = [f_t, tau] = M Omega_max^2 w`` (mixing (3)), so the rotor limits are the box
  ``w_min <= w <= 1``.

Decision vector ``z = [x~_0, w_0, x~_1, w_1, ..., x~_N]``. The cost is quadratic in
``z``, so its Hessian and gradient are exact; only the dynamics are linearised (for the
real-time iteration).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from shiplanding.controllers.codegen import compiled
from shiplanding_env import QuadrotorParams
from shiplanding_env.dynamics import casadi_state_derivative

NX = 12  # quadrotor state
NXA = 16  # augmented stage state [x, w_prev]
NU = 4  # normalised squared rotor speeds


def paper_state_weight() -> np.ndarray:
    """``Q_B = Q_A = Q_N = 10 blkdiag(10 I3, I9)`` (paper section 4)."""
    return 10.0 * np.diag([10.0] * 3 + [1.0] * 9)


@dataclass(frozen=True)
class OCPLayout:
    """Where each stage's variables sit in the decision vector ``z``."""

    horizon: int

    @property
    def size(self) -> int:
        return self.horizon * (NXA + NU) + NXA

    def state_slice(self, k: int) -> slice:
        start = k * (NXA + NU)
        return slice(start, start + NXA)

    def input_slice(self, k: int) -> slice:
        start = k * (NXA + NU) + NXA
        return slice(start, start + NU)

    def states(self, z: np.ndarray) -> np.ndarray:
        """(N+1, 12) predicted quadrotor states."""
        return np.stack([z[self.state_slice(k)][:NX] for k in range(self.horizon + 1)])



class LandingOCP:
    """CasADi functions and solvers for the switched landing OCP.

    Parameters
    ----------
    params : the quadrotor (must be the env's).
    horizon : N (paper: 20).
    sample_time : Ts (paper: 0.1 s).
    rk4_steps : RK4 steps per shooting interval in the prediction model.
    q_b, q_a, q_nb, q_na : 12x12 state weights of (16)-(17).
    q_u : 4x4 weight of ``Delta u`` in physical units (N, N m).
    codegen : compile the dynamics linearisation to C (:mod:`controllers.codegen`).
    disturbance : the prediction model takes a constant world-frame force ``d`` (N, 3) as a parameter
        (offset-free control: an estimator supplies it); then ``dynamics_data(z, d)`` and
        ``solve_nlp(..., disturbance=d)``.
    tilt_limit : bound on |roll| and |pitch| (rad) of every predicted state after the first, or
        ``None``; :meth:`fixed_initial_bounds` widens it where the current state already exceeds it,
        so that the QP stays feasible.
    """

    def __init__(self, params: QuadrotorParams, horizon: int = 20, sample_time: float = 0.1,
                 rk4_steps: int = 2, q_b=None, q_a=None, q_nb=None, q_na=None, q_u=None,
                 codegen: bool = True, disturbance: bool = False, tilt_limit: float | None = None) -> None:
        self.params = params
        self.horizon = horizon
        self.sample_time = sample_time
        self.layout = OCPLayout(horizon)
        self.disturbance = disturbance
        self.tilt_limit = tilt_limit
        q_b = paper_state_weight() if q_b is None else np.asarray(q_b, dtype=float)
        q_a = paper_state_weight() if q_a is None else np.asarray(q_a, dtype=float)
        q_nb = paper_state_weight() if q_nb is None else np.asarray(q_nb, dtype=float)
        q_na = paper_state_weight() if q_na is None else np.asarray(q_na, dtype=float)
        q_u = np.eye(4) if q_u is None else np.asarray(q_u, dtype=float)

        w_lo, w_hi = params.squared_rotor_speed_bounds()
        self.input_matrix = params.mixing_matrix() * w_hi  # u = input_matrix @ w
        self.w_min = w_lo / w_hi
        self.w_hover = params.hover_thrust / (4 * params.thrust_factor * w_hi)

        # One shooting interval: RK4 on the env's equations.
        c = params.dynamics_constants()
        x = ca.SX.sym("x", NX)
        w = ca.SX.sym("w", NU)
        d = ca.SX.sym("d", 3)
        u = ca.mtimes(ca.DM(self.input_matrix), w)
        h = sample_time / rk4_steps
        wrench = (d[0], d[1], d[2], 0.0, 0.0, 0.0) if disturbance else (0.0,) * 6
        xs = x
        for _ in range(rk4_steps):
            k1 = casadi_state_derivative(xs, u, c, wrench)
            k2 = casadi_state_derivative(xs + 0.5 * h * k1, u, c, wrench)
            k3 = casadi_state_derivative(xs + 0.5 * h * k2, u, c, wrench)
            k4 = casadi_state_derivative(xs + h * k3, u, c, wrench)
            xs = xs + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
        if disturbance:
            self.disturbed_step = ca.Function("shoot_d", [x, w, d], [xs], ["x", "w", "d"], ["x_next"])
            self.step_function = ca.Function("shoot", [x, w], [ca.substitute(xs, d, ca.DM.zeros(3))],
                                             ["x", "w"], ["x_next"])
        else:
            self.step_function = ca.Function("shoot", [x, w], [xs], ["x", "w"], ["x_next"])
            self.disturbed_step = None

        n = self.layout.size
        z = ca.SX.sym("z", n)
        ref_b = ca.SX.sym("ref_b", NX, horizon + 1)
        ref_a = ca.SX.sym("ref_a", NX, horizon + 1)
        xi = ca.SX.sym("xi")
        d_param = ca.SX.sym("d_param", 3)
        cost = 0
        gaps = []
        m = ca.DM(self.input_matrix)
        for k in range(horizon + 1):
            xa = z[self.layout.state_slice(k)]
            xk = xa[:NX]
            e_b = xk - ref_b[:, k]
            e_a = xk - ref_a[:, k]
            if k < horizon:
                cost += xi * ca.bilin(ca.DM(q_b), e_b, e_b) + (1 - xi) * ca.bilin(ca.DM(q_a), e_a, e_a)
                wk = z[self.layout.input_slice(k)]
                du = ca.mtimes(m, wk - xa[NX:])
                cost += ca.bilin(ca.DM(q_u), du, du)
                x_next = z[self.layout.state_slice(k + 1)]
                predicted = self.disturbed_step(xk, wk, d_param) if disturbance else self.step_function(xk, wk)
                gaps.append(predicted - x_next[:NX])
                gaps.append(wk - x_next[NX:])
            else:
                cost += xi * ca.bilin(ca.DM(q_nb), e_b, e_b) + (1 - xi) * ca.bilin(ca.DM(q_na), e_a, e_a)
        gap = ca.vertcat(*gaps)
        hessian, gradient = ca.hessian(cost, z)

        # Cost data: z enters only linearly in the gradient (quadratic cost), evaluate at z = 0.
        self.cost_data = ca.Function("cost_data", [ref_b, ref_a, xi],
                                     [hessian, ca.substitute(gradient, z, ca.DM.zeros(n))],
                                     ["ref_b", "ref_a", "xi"], ["H", "g"])
        self.dynamics_data = self._dynamics_data_function(codegen)

        lbz = np.full(n, -np.inf)
        ubz = np.full(n, np.inf)
        for k in range(horizon):
            lbz[self.layout.input_slice(k)] = self.w_min
            ubz[self.layout.input_slice(k)] = 1.0
        self._tilt_indices = np.array([self.layout.state_slice(k).start + i for k in range(1, horizon + 1)
                                       for i in (6, 7)])
        if tilt_limit is not None:
            lbz[self._tilt_indices], ubz[self._tilt_indices] = -tilt_limit, tilt_limit
        self.lbz, self.ubz = lbz, ubz

        qp = {"h": self.cost_data.sparsity_out("H"), "a": self.dynamics_data.sparsity_out("A")}
        self.qp_solver = ca.conic("landing_qp", "hpipm", qp, {
            "N": horizon, "nx": [NXA] * (horizon + 1), "nu": [NU] * horizon + [0],
            "ng": [0] * (horizon + 1), "inf": 1e4, "error_on_fail": False,
            "hpipm": {"mode": "speed", "iter_max": 100, "warm_start": 0},
        })

        params_vec = ca.vertcat(ca.vec(ref_b), ca.vec(ref_a), xi, *([d_param] if disturbance else []))
        nlp = {"x": z, "p": params_vec, "f": cost, "g": gap}
        self.nlp_solver = ca.nlpsol("landing_nlp", "ipopt", nlp, {
            "ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
            "ipopt.max_iter": 200, "ipopt.tol": 1e-8, "error_on_fail": False,
            "ipopt.warm_start_init_point": "yes", "ipopt.mu_init": 1e-3,
        })

    def _dynamics_data_function(self, codegen: bool) -> ca.Function:
        """``z_bar -> (A, b)``: the shooting gaps linearised at ``z_bar`` as ``A z = b``.

        Written with ``map`` over the intervals so that generated C holds one interval's
        code in a loop (small and quick to compile), not N copies.
        """
        n, horizon, step = self.layout.size, self.horizon, NXA + NU
        z = ca.MX.sym("z", n)
        body = ca.reshape(z[: horizon * step], step, horizon)
        following = ca.horzcat(body[:NXA, 1:], z[horizon * step:])  # x~_{k+1}, k = 0..N-1
        x, w = body[:NX, :], body[NXA:, :]
        if self.disturbance:
            d = ca.MX.sym("d", 3)
            predicted = self.disturbed_step.map(horizon)(x, w, ca.repmat(d, 1, horizon))
            inputs, names, name = [z, d], ["z", "d"], "shiplanding_dynamics_data_d"
        else:
            predicted = self.step_function.map(horizon)(x, w)
            inputs, names, name = [z], ["z"], "shiplanding_dynamics_data"
        gap = ca.vec(ca.vertcat(predicted - following[:NX, :], w - following[NX:, :]))
        jac = ca.jacobian(gap, z)
        function = ca.Function(name, inputs, [jac, ca.mtimes(jac, z) - gap], names, ["A", "b"])
        return compiled(function) if codegen else function

    def linearise(self, z: np.ndarray, disturbance=None) -> tuple:
        """``(A, b)`` of the shooting gaps at ``z`` (with the force ``disturbance`` where the model takes one)."""
        if self.disturbance:
            return self.dynamics_data(z, np.zeros(3) if disturbance is None else np.asarray(disturbance, dtype=float))
        return self.dynamics_data(z)

    def fixed_initial_bounds(self, x0_aug: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of ``z`` with the first stage state fixed to ``x0_aug`` (and the tilt bound, if any, widened to
        the current tilt plus 0.35 rad where that is larger: a state the bound cannot hold at once)."""
        lbz, ubz = self.lbz.copy(), self.ubz.copy()
        lbz[self.layout.state_slice(0)] = x0_aug
        ubz[self.layout.state_slice(0)] = x0_aug
        if self.tilt_limit is not None:
            limit = max(self.tilt_limit, abs(x0_aug[6]) + 0.35, abs(x0_aug[7]) + 0.35)
            lbz[self._tilt_indices], ubz[self._tilt_indices] = -limit, limit
        return lbz, ubz

    def hover_guess(self, x0_aug: np.ndarray) -> np.ndarray:
        """A trajectory guess: stay at ``x0`` with hover inputs."""
        z = np.zeros(self.layout.size)
        for k in range(self.horizon + 1):
            z[self.layout.state_slice(k)] = x0_aug
            if k < self.horizon:
                z[self.layout.input_slice(k)] = self.w_hover
        return z

    def solve_qp(self, z_bar: np.ndarray, lin: tuple, cost: tuple, bounds: tuple):
        """One Gauss-Newton QP at ``z_bar``; returns (z, success, status)."""
        a, b = lin
        h, g = cost
        lbz, ubz = bounds
        sol = self.qp_solver(h=h, g=g, a=a, lba=b, uba=b, lbx=lbz, ubx=ubz, x0=z_bar)
        stats = self.qp_solver.stats()
        z = np.asarray(sol["x"]).ravel()
        return z, bool(stats.get("success", False)), str(stats.get("return_status", ""))

    def solve_nlp(self, z_guess: np.ndarray, ref_b: np.ndarray, ref_a: np.ndarray, xi: float,
                  bounds: tuple, disturbance=None):
        """Converged solve with IPOPT; returns (z, success, status)."""
        extra = []
        if self.disturbance:
            extra = [np.zeros(3) if disturbance is None else np.asarray(disturbance, dtype=float)]
        p = np.concatenate([ref_b.ravel(order="F"), ref_a.ravel(order="F"), [xi], *extra])
        lbz, ubz = bounds
        sol = self.nlp_solver(x0=z_guess, p=p, lbx=lbz, ubx=ubz, lbg=0.0, ubg=0.0)
        stats = self.nlp_solver.stats()
        z = np.asarray(sol["x"]).ravel()
        return z, bool(stats.get("success", False)), str(stats.get("return_status", ""))

    def shift(self, z: np.ndarray, disturbance=None) -> np.ndarray:
        """Shift a solution one interval ahead (the RTI warm start); extend with the last input."""
        lay = self.layout
        out = np.empty_like(z)
        step = NXA + NU
        out[: lay.size - step] = z[step:]
        last_x = z[lay.state_slice(self.horizon)]
        last_w = z[lay.input_slice(self.horizon - 1)]
        out[lay.input_slice(self.horizon - 1)] = last_w
        if disturbance is not None and self.disturbance:
            x_next = np.asarray(self.disturbed_step(last_x[:NX], last_w, disturbance)).ravel()
        else:
            x_next = np.asarray(self.step_function(last_x[:NX], last_w)).ravel()
        out[lay.state_slice(self.horizon)] = np.concatenate([x_next, last_w])
        return out

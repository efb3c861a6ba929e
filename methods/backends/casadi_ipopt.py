"""``casadi_ipopt``: the NLP on CasADi SX (expanded), solved by CasADi's bundled IPOPT, exact Hessian."""

from __future__ import annotations

import casadi as ca
import numpy as np

from .base import IPOPT_COMMON, Backend, Prepared, SolveResult, solver_options
from .casadi_nlp import CasadiNLP


class CasadiPrepared(Prepared):
    def __init__(self, nlp: CasadiNLP, options: dict):
        self.nlp = nlp
        prob = nlp.problem()
        opts = {"ipopt": {**IPOPT_COMMON, **options}, "print_time": False, "record_time": True, "error_on_fail": False}
        # derivatives built block by block where the transcription declared its structure
        # (nlp.structure); else nlpsol differentiates the whole problem
        opts.update(nlp.structured_derivatives() or {})
        self.solver = ca.nlpsol("solver", "ipopt", prob, opts)
        # IPOPT reports f and g at its last iterate; honor_original_bounds then moves x back
        # inside the bounds (~1e-8). Evaluate both at the x returned, as the Pyomo back end does.
        self.fg = ca.Function("fg", [prob["x"]], [prob["f"], prob["g"]])
        self._prob = prob
        self._kkt = None  # grad f and the sparse Jacobian of g, built at the first KKT check
        self.lbx, self.ubx, self.x0 = nlp.bounds()
        self.lbg, self.ubg = nlp.constraint_bounds()

    def solve(self) -> SolveResult:
        sol = self.solver(x0=self.x0, lbx=self.lbx, ubx=self.ubx, lbg=self.lbg, ubg=self.ubg)
        st = self.solver.stats()
        f, g = self.fg(sol["x"])
        return SolveResult(
            w=np.asarray(sol["x"]).ravel(),
            cost=float(f),
            g=np.asarray(g).ravel(),
            status=str(st.get("return_status", "unknown")),
            converged=bool(st.get("success", False)),
            iterations=int(st.get("iter_count", -1)),
            solver_time_s=float(st["t_wall_total"]) if "t_wall_total" in st else None,
            lam_g=np.asarray(sol["lam_g"]).ravel(), lam_x=np.asarray(sol["lam_x"]).ravel(),
        )

    def kkt_data(self, res: SolveResult) -> dict:
        if self._kkt is None:
            x, f, g = self._prob["x"], self._prob["f"], self._prob["g"]
            self._kkt = ca.Function("kkt", [x], [ca.gradient(f, x), ca.jacobian(g, x)])
        grad_f, jac = self._kkt(res.w)
        return {"grad_f": np.asarray(grad_f).ravel(), "jac_g": jac.sparse(), "lam_g": res.lam_g, "lam_x": res.lam_x,
                "g": res.g, "w": res.w, "lbg": self.lbg, "ubg": self.ubg, "lbx": self.lbx, "ubx": self.ubx}


class CasadiIpopt(Backend):
    name = "casadi_ipopt"
    family = "ipopt"

    @classmethod
    def versions(cls) -> dict:
        from ..provenance import ipopt_versions

        return {"ipopt": ipopt_versions()["ipopt_casadi"]}

    def prepare(self, transcription, tolerances="tight") -> CasadiPrepared:
        nlp = CasadiNLP()
        transcription.build(nlp)
        return CasadiPrepared(nlp, solver_options(tolerances, "ipopt"))

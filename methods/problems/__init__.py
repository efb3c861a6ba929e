"""Problems: the paper's CDPR, and the known-optimum problems of the test suite."""

from __future__ import annotations

from ..config import CDPRParams, load_params
from ..ocp import OCP
from .cdpr import OBJECTIVES, cdpr_ocp
from .known import KNOWN_OPTIMA, block_move, bryson_denham, hypersensitive, min_time_block_move

#: problems selectable by name in the CLI; the CDPR takes (params, objective)
PROBLEMS = ("cdpr", "block_move", "bryson_denham", "hypersensitive", "min_time_block_move")


def make_problem(name: str, params: CDPRParams | None = None, objective: str = "tension") -> OCP:
    if name == "cdpr":
        return cdpr_ocp(params or load_params(), objective)
    factories = {"block_move": block_move, "bryson_denham": bryson_denham, "hypersensitive": hypersensitive,
                 "min_time_block_move": min_time_block_move}
    try:
        return factories[name]()
    except KeyError:
        raise ValueError(f"unknown problem '{name}'; choose one of: {', '.join(PROBLEMS)}") from None


__all__ = ["OBJECTIVES", "PROBLEMS", "KNOWN_OPTIMA", "make_problem", "cdpr_ocp"]

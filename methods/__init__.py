"""Reproducible benchmark of direct collocation methods on the CDPR of Badrikouhi & Bamdad (2024).

Subpackages and modules, in the order a newcomer reads them:

- ``config``: the validated parameter object (defaults in ``data/cdpr.yaml``).
- ``mathops``: math namespaces (NumPy, CasADi, Pyomo) so the model is written once.
- ``cdpr``: the robot: kinematics (Eqs. 7-8), Jacobian (Eq. 15), dynamics (Eqs. 16-17).
- ``ocp``: the problem-agnostic optimal control problem interface.
- ``problems``: the CDPR problem and the known-optimum test problems.
- ``transcriptions``: one module per direct transcription, with a registry.
- ``backends``: one module per NLP back end, with a registry.
"""

__version__ = "0.1.0"

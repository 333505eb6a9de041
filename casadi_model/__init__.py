"""casadi_model: 6-DOF dynamics of a hermetic compressor pump on helical springs.

Physics is written once, in CasADi SX (:mod:`casadi_model.assembly`), and evaluated
numerically through the same Functions; studies are YAML files run by ``casadi-model run``.

Examples
--------
>>> import casadi_model
>>> casadi_model.__version__
'0.1.0'
"""

__version__ = "0.1.0"

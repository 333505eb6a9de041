"""An optimisation in a script: run the paper's optimisation 1 (studies/opt_stiffness.yaml)
and read its result as DataFrames, without writing a results folder.

``python examples/optimise_to_dataframe.py [out_folder]`` (with a folder, the results are
also saved there, as ``casadi-model run`` would).
"""

import sys
from pathlib import Path

import casadi_model as cm

ROOT = Path(__file__).resolve().parents[1]
study = cm.load_study(ROOT / "studies" / "opt_stiffness.yaml")
result = cm.run(study)  # IPOPT on the symbolic model, verified by grid, multistart and SLSQP

optimum = result.summary["optimum"]
print(
    f"{study.title}: {optimum['status']}, objective {optimum['objective']:.5f} "
    f"{result.summary['objective_unit']}"
)
variables = result.to_pandas("variables")
print(
    variables[["variable", "lower", "upper", "pump_value", "optimum", "active_bound"]].to_string(
        index=False
    )
)
print("\ntables:", ", ".join(sorted(result.tables)))
if len(sys.argv) > 1:
    out = Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    result.save(out)
    print(f"saved to {sys.argv[1]}")

"""DVC stage sewing-table: Tab. 3.2 beside the thesis's numbers, the Pareto front."""

from _common import ROOT, folder, params

from realgap.sewing.report import stage_table

if __name__ == "__main__":
    stage_table(params("sewing-table"), ROOT / "reports/sewing/sensitivity", folder("reports", "sewing"))

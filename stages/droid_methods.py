"""DVC stage droid-methods: the spec each policy method trains on (Phi_init, mu_opt, Phi* and its widened form)."""

from _common import ROOT, folder, params

from realgap.droid.methods import stage_methods

if __name__ == "__main__":
    stage_methods(params("droid-methods"), ROOT / "models/droid", ROOT / "reports/droid", folder("models", "droid_methods"))

"""DVC stage tactile-encode: sim autoencoder and real encoder into one latent; latent vs raw sim-real MSE; Fig. 6.4."""

from _common import ROOT, folder, params

from realgap.tactile.pipeline import stage_encode

if __name__ == "__main__":
    stage_encode(params("tactile-encode"), ROOT / "data/tactile/calibration", ROOT / "data/tactile/indent",
                 ROOT / "models/tactile/omega.npz", folder("models", "tactile_encoders"), folder("reports", "tactile"))

from armvae.study import expand_runs, model_families, model_name


def test_model_names():
    assert model_name(None, None) == "ae"
    assert model_name(5.0, 0.1) == "vae_beta5_gamma0.1"
    assert model_name(0.1, 100.0) == "vae_beta0.1_gamma100"


def test_default_grid_trains_each_shared_pair_once(default_config):
    models = model_families(default_config["families"])
    # AE + VAE (1,0) + 4 more beta-VAE + 7 more Decorr VAE + 5 x 7 beta-Decorr VAE
    assert len(models) == 1 + 1 + 4 + 7 + 35
    assert models[(1.0, 0.0)] == ("VAE", "beta-VAE", "Decorr VAE")
    assert models[(None, None)] == ("AE",)
    assert models[(100.0, 10.0)] == ("beta-Decorr VAE",)


def test_runs_cover_variants_and_seeds(config):
    config["training"]["seeds"] = [0, 1]
    runs = expand_runs(config)
    assert len(runs) == 2 * 2 * 48
    assert len({run.key for run in runs}) == len(runs)
    ae = [r for r in runs if r.model == "ae"]
    assert {(r.variant, r.seed) for r in ae} == {("2d", 0), ("2d", 1), ("3d", 0), ("3d", 1)}
    assert all(r.beta is None and r.gamma is None for r in ae)

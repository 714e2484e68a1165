"""Small Monte-Carlo settings shared by the tests that run real robust jobs (the dashboard seed
and the nested-progress test): 16 samples and a 3 × 3 margin grid, one worker."""

SMALL_ROBUSTNESS = {
    "margin_samples": 4,
    "delay_grid": [0.0, 1.0, 2.0],
    "scale_grid": [0.5, 1.0, 2.0],
    "workers": 1,
    "step": 0.05,
}
SMALL_SAMPLES = 16

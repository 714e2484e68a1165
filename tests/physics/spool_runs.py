"""The spool-hedgepeth deployment the spool tests share: 500 N m until 60 s, ramped off over 5 s,
paying out at 0.3 then 1.5 m/s; fully out at t = 78.70 s (rate gain 1 /s)."""


def spool_hedgepeth_case(**law) -> dict:
    """The case as a dict, with law fields ``law`` changed."""
    return {
        "model": {"kind": "spool-coiled"},
        "law": {
            "name": "spool-hedgepeth",
            "torque_max": 500.0,
            "release_time": 60.0,
            "ramp_time": 5.0,
            "slow_rate": 0.3,
            "fast_rate": 1.5,
            **law,
        },
        "simulation": {"t_end": 400.0},
    }

"""ncsmac from Python: simulate scenario files and get KPIs and traces as numpy arrays.

    import ncsmac
    result = ncsmac.run("experiments/paper/contention_free.toml",
                        {"network.loops": 15, "protocol.name": "pmef"}, repetitions=4)
    result["network"]["mean_mse"]          # one value per repetition
    result["loops"]["mean_aoi"]            # [repetition, loop]
    ncsmac.inspect("experiments/paper/contention_free.toml")[0]["P"]
    ncsmac.bound("experiments/paper/contention_free.toml", {"medium.preset": "ideal"})

KPI names are the result store's columns (docs/results-store.md). Scenario errors raise
ncsmac.ConfigError (a ValueError) naming the file and the key. docs/python.md has more.
"""
from ._ncsmac import ConfigError, __version__, bound, inspect, protocols, run, sweep

__all__ = ["ConfigError", "__version__", "bound", "inspect", "protocols", "run", "sweep"]

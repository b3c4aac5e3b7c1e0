from hypothesis import settings

# Derandomised: CI must not turn red on a fresh random draw; new examples come from changing the
# strategies on purpose (and the example database keeps any failure found while developing).
settings.register_profile("safespeed", derandomize=True, deadline=None)
settings.load_profile("safespeed")

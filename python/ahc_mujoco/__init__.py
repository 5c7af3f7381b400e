"""ahc_mujoco: the Python side of the AHC project.

ray_campaign: the Ray engine of `ahc campaign --engine ray` (the cases as Ray tasks).
"""
